// Every checked claim ({{metric = value}}, core/io/claims.h) in the presets' descriptions and
// notes and in the lessons, checked against the run it is about (issue 22 point 5): the
// scene, one of its comparisons, or another preset named in the claim. Each run needed is
// made once.
#include <QDir>
#include <QFile>
#include <QtTest>
#include <map>
#include <tuple>

#include "core/io/claims.h"
#include "core/io/scene_io.h"
#include "core/sim/simulation.h"

using namespace dal;

namespace {
struct Where {
  std::string file;
  Claim claim;
  std::string scene;  ///< the scene the claim is about
};

std::string readText(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll().toStdString() : std::string();
}
}  // namespace

class TestClaims : public QObject {
  Q_OBJECT
 private slots:
  void claimSyntax() {
    const auto c = findClaims("a {{raised_steps = 5171}} b {{c2.max_path_error = 1.24e-6}} "
                              "{{joint_limits_case_III:final_r_A1 = 0.407 ~ 0.002}} {{contacts = 2 ~ 50%}}",
                              "t");
    QCOMPARE(int(c.size()), 4);
    QCOMPARE(c[0].metric, std::string("raised_steps"));
    QCOMPARE(c[0].tolerance, 0.5);
    QVERIFY(c[0].holds(5171) && c[0].holds(5171.4) && !c[0].holds(5172));
    QCOMPARE(c[1].comparison, 2);
    QVERIFY(c[1].holds(1.2449e-6) && !c[1].holds(1.246e-6));
    QCOMPARE(c[2].scene, std::string("joint_limits_case_III"));
    QCOMPARE(c[2].tolerance, 0.002);
    QCOMPARE(c[3].tolerance, 1.0);
    QCOMPARE(showClaims("w1 for {{raised_steps = 5171}} steps, {{c1.final_path_error = 0.35 ~ 0.01}} m, above {{min_q_B1 >= -0.59}}"),
             std::string("w1 for 5171 steps, 0.35 m, above -0.59"));
    const auto b = findClaims("{{c1.min_q_B1 > -0.59}} {{max_relative_position_error <= 1e-7}}", "t");
    QCOMPARE(b[0].op, std::string(">"));
    QVERIFY(b[0].holds(-0.584) && !b[0].holds(-0.59) && !b[0].holds(-0.6));
    QCOMPARE(b[1].op, std::string("<="));
    QVERIFY(b[1].holds(1e-7) && !b[1].holds(1.1e-7));
    for (const char* bad : {"{{raised_steps}}", "{{raised_steps = many}}", "{{x = 1 ~ -2}}", "{{c0.x = 1}}", "{{x = 1", "{{x < 1 ~ 0.1}}"}) {
      bool threw = false;
      try {
        findClaims(bad, "lesson.md");
      } catch (const Error& e) {
        threw = std::string(e.what()).rfind("lesson.md: ", 0) == 0;
      }
      QVERIFY2(threw, bad);
    }
  }

  void everyClaimHolds() {
    const QString scenes = QStringLiteral(DAL_SCENES_DIR), lessons = QStringLiteral(DAL_LESSONS_DIR);
    std::map<std::string, Scene> presets;
    for (const QString& f : QDir(scenes).entryList({"*.json"}, QDir::Files)) {
      const Scene s = loadScene((scenes + "/" + f).toStdString()).scene;
      presets[s.name] = s;
    }
    std::vector<Where> claims;
    for (const auto& [name, s] : presets) {
      std::string text = s.description;
      for (const std::string& n : s.notes) text += "\n" + n;
      for (const Claim& c : findClaims(text, "scenes/" + name + ".json"))
        claims.push_back({"scenes/" + name + ".json", c, c.scene.empty() ? name : c.scene});
    }
    // Each lesson once; its own scene is the preset of its name.
    for (const QString& f : QDir(lessons).entryList({"*.md"}, QDir::Files)) {
      const std::string id = QFileInfo(f).completeBaseName().toStdString();
      for (const Claim& c : findClaims(readText(lessons + "/" + f), "lessons/" + f.toStdString())) {
        const std::string scene = c.scene.empty() ? id : c.scene;
        QVERIFY2(presets.count(scene), ("lessons/" + f.toStdString() + ": " + c.text + ": no preset " + scene +
                                        " (name the scene: {{scene:metric = value}})").c_str());
        claims.push_back({"lessons/" + f.toStdString(), c, scene});
      }
    }
    // One run per (scene, comparison).
    std::map<std::pair<std::string, int>, Metrics> runs;
    QStringList failed;
    for (const Where& w : claims) {
      const auto key = std::make_pair(w.scene, w.claim.comparison);
      if (!runs.count(key)) {
        const Scene& s = presets.at(w.scene);
        QVERIFY2(w.claim.comparison <= static_cast<int>(s.comparisons.size()),
                 (w.file + ": " + w.claim.text + ": " + w.scene + " has no such comparison").c_str());
        Simulation sim(w.claim.comparison ? variantOf(s, s.comparisons[w.claim.comparison - 1], s.name) : s);
        sim.run();
        runs[key] = sim.metrics();
      }
      const Metrics& m = runs.at(key);
      const auto it = m.find(w.claim.metric);
      const QString at = QString::fromStdString(w.file + ": " + w.claim.text);
      if (it == m.end()) {
        failed << at + ": the run has no metric " + QString::fromStdString(w.claim.metric);
      } else if (!w.claim.holds(it->second)) {
        failed << at + QString(": the run gives %1").arg(it->second, 0, 'g', 8);
      }
    }
    qInfo("%zu claims over %zu runs", claims.size(), runs.size());
    QVERIFY2(failed.isEmpty(), qPrintable(failed.join("\n")));
    QVERIFY(claims.size() >= 420);  // the ones written so far: a lost claim is a lost check
  }
};

QTEST_APPLESS_MAIN(TestClaims)
#include "test_claims.moc"
