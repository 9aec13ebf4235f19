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
    // A measure of the samples (core/sim/measure.h) and a difference of two runs' metrics.
    const auto m = findClaims("{{c1.part_t(joint_positions, c2, 1e-3) = 25.75}} {{fault_r_B2 - c4.fault_r_B2 = 0.011}}", "t");
    QCOMPARE(m[0].comparison, 1);
    QCOMPARE(m[0].metric, std::string("part_t(joint_positions, c2, 1e-3)"));
    QCOMPARE(claimRuns(m[0]), (std::vector<int>{1, 2}));
    QCOMPARE(m[1].combine, '-');
    QCOMPARE(m[1].other_comparison, 4);
    QCOMPARE(claimRuns(m[1]), (std::vector<int>{0, 4}));
    for (const char* bad : {"{{raised_steps}}", "{{raised_steps = many}}", "{{x = 1 ~ -2}}", "{{c0.x = 1}}", "{{x = 1", "{{x < 1 ~ 0.1}}",
                            "{{max(path_error = 1}}", "{{gap(joint_positions, 2) = 0}}"}) {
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
    // One run per (scene, comparison); a scene's runs are made together (a claim may compare
    // two of them) and their samples kept only while that scene's claims are checked.
    std::map<std::string, std::vector<const Where*>> byScene;
    for (const Where& w : claims) byScene[w.scene].push_back(&w);
    QStringList failed;
    size_t runCount = 0;
    for (const auto& [name, list] : byScene) {
      const Scene& s = presets.at(name);
      struct Run {
        Scene scene;
        std::vector<Sample> samples;
        Metrics metrics;
      };
      std::map<int, Run> runs;
      std::map<int, bool> keep;  // the run's samples are read by a measure
      for (const Where* w : list)
        for (int k : claimRuns(w->claim)) keep[k] = keep[k] || claimReadsSamples(w->claim);
      for (const auto& [k, samples] : keep) {
        QVERIFY2(k <= static_cast<int>(s.comparisons.size()),
                 (name + " has no comparison " + std::to_string(k) + " (claimed in " + list.front()->file + ")").c_str());
        Run& r = runs[k];
        r.scene = k ? variantOf(s, s.comparisons[k - 1], s.name) : s;
        Simulation sim(r.scene);
        sim.run();
        r.metrics = sim.metrics();
        if (samples) r.samples = sim.samples();
        ++runCount;
      }
      for (const Where* w : list) {
        const QString at = QString::fromStdString(w->file + ": " + w->claim.text);
        try {
          const double v = claimValue(w->claim, [&](int k) {
            const Run& r = runs.at(k);
            return ClaimRun{&r.scene, &r.samples, &r.metrics};
          });
          if (!w->claim.holds(v)) failed << at + QString(": the run gives %1").arg(v, 0, 'g', 8);
        } catch (const Error& e) {
          failed << at + ": " + e.what();
        }
      }
    }
    qInfo("%zu claims over %zu runs", claims.size(), runCount);
    for (const QString& f : failed) qWarning("%s", qPrintable(f));  // each in full (QVERIFY2 cuts a long message)
    QVERIFY2(failed.isEmpty(), qPrintable(failed.join("\n")));
    QVERIFY(claims.size() >= 556);  // the ones written so far: a lost claim is a lost check
  }
};

QTEST_APPLESS_MAIN(TestClaims)
#include "test_claims.moc"
