// Every preset says in its notes which pseudo-inverse it uses (controller.pseudo_inverse,
// issue 22) and whether the other reading changes its run; this checks each claim by
// running the preset under both readings.
#include <QtTest>

#include <filesystem>

#include "core/io/scene_io.h"
#include "core/sim/simulation.h"

using namespace dal;
namespace fs = std::filesystem;

namespace {
std::vector<Sample> run(const Scene& s) {
  Simulation sim(s);
  sim.setReport(false);  // the command is the same; the teaching quantities are not compared
  sim.run();
  return sim.samples();
}
}  // namespace

class TestReadingsPresets : public QObject {
  Q_OBJECT
 private slots:
  void pseudoInverseNoteHolds_data() {
    QTest::addColumn<QString>("file");
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(DAL_SCENES_DIR))
      if (e.path().extension() == ".json") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    QVERIFY(files.size() > 20);
    for (const std::string& f : files)
      QTest::newRow(fs::path(f).stem().string().c_str()) << QString::fromStdString(f);
  }
  void pseudoInverseNoteHolds() {
    QFETCH(QString, file);
    const Scene s = loadScene(file.toStdString()).scene;
    std::string note;
    for (const std::string& n : s.notes)
      if (n.rfind("Pseudo-inverse: ", 0) == 0) note = n;
    QVERIFY2(!note.empty(), "no note says which pseudo-inverse the scene uses");
    QCOMPARE(s.controller.pseudo_inverse, PseudoInverse::Filtered);
    QVERIFY(note.rfind("Pseudo-inverse: filtered", 0) == 0);
    Scene mp = s;
    mp.controller.pseudo_inverse = PseudoInverse::MoorePenrose;
    const std::vector<Sample> a = run(s), b = run(mp);
    QCOMPARE(a.size(), b.size());
    bool damped = false, same = true;
    for (size_t i = 0; i < a.size(); ++i) {
      damped |= (a[i].degraded & kDamped) != 0;
      same &= a[i].q == b[i].q && a[i].dq == b[i].dq;
    }
    if (note.find("the filter never acts in this run, so plain Moore-Penrose gives the same run") != std::string::npos) {
      QVERIFY2(!damped, "the note says the filter never acts, but a step was damped");
      QVERIFY2(same, "the note says Moore-Penrose gives the same run, but it differs");
    } else if (note.find("the SNS's rank test reads it") != std::string::npos) {
      // No step is damped, but the SNS refuses saturation sets the filter would damp.
      QVERIFY2(!damped, "the note says the filter never damps a step, but a step was damped");
      QVERIFY2(!same, "the note says the SNS's rank test makes the runs differ, but they agree");
    } else {
      QVERIFY2(note.find("here it matters") != std::string::npos, note.c_str());
      QVERIFY2(damped && !same, "the note says the reading matters, but the runs agree");
    }
  }
};

QTEST_GUILESS_MAIN(TestReadingsPresets)
#include "test_readings_presets.moc"
