// Headless --exercise (issue 26 point 3), the built binary run as a lecturer runs it: for
// every exercise of every lesson, the untouched preset is not reached (exit 1, the measured
// values printed) and a saved file with the exercise's solution is (exit 0); the lines it
// prints are core's evaluateExercise on the same run (the function the dock calls). A bad
// N or LABEL, a bad file and a bad goal in the lesson exit 2 with the reason.
#include <QTemporaryDir>
#include <QtTest>

#include <filesystem>
#include <set>

#include "tests/common/run_app.h"
#include "core/io/atomic_file.h"
#include "core/io/scene_io.h"
#include "core/io/exercise.h"

using namespace dal;
using dal::testing::runApp;

namespace {

QString presetFile(const std::string& name) { return QString::fromStdString(std::string(DAL_SCENES_DIR) + "/" + name + ".json"); }

/// The preset with the solution applied as --set applies it, saved as a student saves it.
QString saveSolution(const Exercise& e, const QString& dir, int n) {
  const std::string src = presetFile(e.preset).toStdString();
  nlohmann::json j = parseSceneText(readFile(src), src);
  for (const auto& [path, value] : e.solution) applyOverride(j, path, value);
  const Scene s = parseSceneJson(j, src).scene;
  const QString out = dir + QString("/solution_%1.json").arg(n);
  saveScene(s, out.toStdString());
  return out;
}

/// The lines evaluateExercise gives for the run of `file` (what --exercise prints under goal:).
QStringList expectedLines(const QString& file, int index) {
  const Scene s = loadScene(file.toStdString()).scene;
  const std::vector<Exercise> list = loadExercises(s);
  Simulation sim(s);
  sim.run();
  const ExerciseResult r = evaluateExercise(list.at(index), s, sim.samples(), sim.metrics(), true);
  QStringList out;
  for (const ClauseResult& c : r.clauses) out << "  " + QString::fromStdString(c.line());
  if (!r.score_line.empty()) out << QString::fromStdString(r.score_line);
  out << "verdict: " + QString::fromStdString(r.headline());
  return out;
}

}  // namespace

class TestExercises : public QObject {
  Q_OBJECT
 private slots:
  void everyExerciseGradesItsPresetAndItsSolution() {
    QTemporaryDir tmp;
    std::set<std::string> seen;
    int n = 0;
    for (const auto& f : std::filesystem::directory_iterator(DAL_SCENES_DIR)) {
      if (f.path().extension() != ".json") continue;
      const Scene s = loadScene(f.path().string()).scene;
      const std::string lesson = lessonPath(s);
      if (!seen.insert(lesson).second) continue;
      const std::vector<Exercise> list = loadExercises(s);
      for (size_t i = 0; i < list.size(); ++i) {
        const Exercise& e = list[i];
        const QString N = QString::number(i + 1);
        const QString what = QString::fromStdString(lesson + ": " + e.label);
        // Untouched: not reached, each clause with its measured value.
        const auto r0 = runApp({"--headless", presetFile(e.preset), "--exercise", N});
        QVERIFY2(r0.code == 1, qPrintable(what + "\n" + r0.out + r0.err));
        QVERIFY2(r0.out.contains("verdict: not reached"), qPrintable(r0.out));
        QVERIFY2(r0.out.contains(" = "), qPrintable(r0.out));
        for (const QString& l : expectedLines(presetFile(e.preset), static_cast<int>(i)))
          QVERIFY2(r0.out.contains(l), qPrintable(what + ": missing\n" + l + "\nin\n" + r0.out));
        // The solution, saved: reached, by its label too.
        const QString sol = saveSolution(e, tmp.path(), ++n);
        const auto r1 = runApp({"--headless", sol, "--exercise", QString::fromStdString(e.label)});
        QVERIFY2(r1.code == 0, qPrintable(what + "\n" + r1.out + r1.err));
        QVERIFY2(r1.out.contains("verdict: reached at t = "), qPrintable(r1.out));
        for (const QString& l : expectedLines(sol, static_cast<int>(i)))
          QVERIFY2(r1.out.contains(l), qPrintable(what + ": missing\n" + l + "\nin\n" + r1.out));
      }
    }
    QCOMPARE(seen.size(), size_t(12));
  }

  void badInputExitsTwoWithTheReason() {
    const QString scene = presetFile("obstacle_wheelchair");
    auto r = runApp({"--headless", scene, "--exercise", "9"});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("--exercise 9: no such exercise") && r.err.contains("1 \"clear of the bottle\""),
             qPrintable(r.err));
    r = runApp({"--headless", scene, "--exercise", "no such label"});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("no such exercise"), qPrintable(r.err));
    QTemporaryDir tmp;
    const QString bad = tmp.path() + "/bad.json";
    writeFileAtomic(bad.toStdString(), "{\"schema\": \"dualarm-lab/scene/1\", \"name\": ");
    r = runApp({"--headless", bad, "--exercise", "1"});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("bad.json"), qPrintable(r.err));
    r = runApp({"--headless", scene, "--exercise", "1", "--sweep", "tasks[2].gain=1,2"});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("--exercise grades one run"), qPrintable(r.err));
    // A bad goal in a lesson: the run is refused naming the file, the exercise and the field.
    const std::string lessons = tmp.path().toStdString();
    writeFileAtomic(lessons + "/obstacle_wheelchair.md",
                    "# x\n\n```exercise\nlabel: a\ntask: t\ngoal: max_path_error < 1\nhint: h\n```\n\n"
                    "```exercise\nlabel: b\ntask: t\ngoal: all t: min_distanse > 0\nhint: h\n```\n");
    qputenv("DAL_LESSONS_DIR", tmp.path().toUtf8());
    r = runApp({"--headless", scene, "--exercise", "1"});
    qunsetenv("DAL_LESSONS_DIR");
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("obstacle_wheelchair.md: exercise 2 (b): goal: \"all t: min_distanse > 0\": no "
                            "per-sample quantity \"min_distanse\""),
             qPrintable(r.err));
  }
};

QTEST_GUILESS_MAIN(TestExercises)
#include "test_exercises.moc"
