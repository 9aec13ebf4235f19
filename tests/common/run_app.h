#pragma once
// The built dualarm-lab binary run as a user runs it (QProcess, offscreen), for the tests
// of the headless mode. Needs DAL_APP_PATH.
#include <QProcess>
#include <QString>
#include <QStringList>

namespace dal::testing {

struct AppResult {
  int code = -1;
  QString out, err;
};

inline AppResult runApp(const QStringList& args) {
  QProcess p;
  p.setProgram(QStringLiteral(DAL_APP_PATH));
  p.setArguments(args);
  auto env = QProcessEnvironment::systemEnvironment();
  env.insert("QT_QPA_PLATFORM", "offscreen");
  p.setProcessEnvironment(env);
  p.start();
  AppResult r;
  if (!p.waitForFinished(120000)) {
    p.kill();
    p.waitForFinished();
    r.err = "timed out";
    return r;
  }
  r.code = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
  r.out = QString::fromUtf8(p.readAllStandardOutput());
  r.err = QString::fromUtf8(p.readAllStandardError());
  return r;
}

}  // namespace dal::testing
