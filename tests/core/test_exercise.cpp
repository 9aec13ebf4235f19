// Exercises (issue 26): the lesson's ```exercise blocks parsed, a bad goal named by file,
// exercise and field, and the verdict of each clause form (metric, all, any, at) on a run so
// far and finished, with the score's formula; every preset's lesson has two exercises or
// more that load on it.
#include <QtTest>

#include <cmath>
#include <filesystem>
#include <set>

#include "core/io/scene_io.h"
#include "core/io/exercise.h"

using namespace dal;

namespace {

Scene preset(const std::string& name) { return loadScene(std::string(DAL_SCENES_DIR) + "/" + name + ".json").scene; }

std::string block(const std::string& body) { return "text\n\n```exercise\n" + body + "```\n"; }
const char* kGood =
    "label: first\ntask: a task\n  on two lines\ngoal: max_path_error < 1e-3\nhint: h\n";

/// The message findExercises (then checkExercise on `scene`) throws for a lesson text, or "".
std::string problem(const std::string& text, const Scene* scene = nullptr) {
  try {
    const std::vector<Exercise> list = findExercises(text, "lesson.md");
    if (scene)
      for (size_t i = 0; i < list.size(); ++i) checkExercise(list[i], static_cast<int>(i), *scene, "lesson.md");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

/// A run of `n` samples every `dt` whose path error is f(t).
std::vector<Sample> run(int n, double dt, double (*f)(double)) {
  std::vector<Sample> out(n);
  for (int i = 0; i < n; ++i) {
    out[i].t = i * dt;
    out[i].path_error = f(out[i].t);
  }
  return out;
}

Exercise one(const std::string& goal, const std::string& score = "") {
  const std::string text =
      block("label: x\ntask: t\ngoal: " + goal + "\nhint: h\n" + (score.empty() ? "" : "score: " + score + "\n"));
  return findExercises(text, "lesson.md").at(0);
}

}  // namespace

class TestExercise : public QObject {
  Q_OBJECT
 private slots:
  void parsesEveryField() {
    const std::string text =
        block(kGood) + block("label: second\ntask: t\ngoal: all t in [0.5, T]: relative_error.position < 1e-6 and "
                             "any t < 2: min_distance < min_distance.d_T and at t = 3: scale >= 0.5\n"
                             "score: max_path_error from 0.1 to 0.001 log\nhint: h\npreset: obstacle_wheelchair\n"
                             "solution: tasks[2].enabled=true; obstacles[0].center=[0.2, 0.4]\n");
    const std::vector<Exercise> l = findExercises(text, "lesson.md");
    QCOMPARE(l.size(), size_t(2));
    QCOMPARE(l[0].task, std::string("a task on two lines"));
    QCOMPARE(l[0].goal.size(), size_t(1));
    QVERIFY(l[0].goal[0].kind == GoalClause::Kind::Metric);
    QCOMPARE(l[0].goal[0].cmp.value, 1e-3);
    const Exercise& e = l[1];
    QCOMPARE(e.goal.size(), size_t(3));
    QVERIFY(e.goal[0].kind == GoalClause::Kind::All);
    QCOMPARE(e.goal[0].from, 0.5);
    QVERIFY(e.goal[0].to_T && e.goal[0].bounded_from && e.goal[0].bounded_to);
    QVERIFY(e.goal[1].kind == GoalClause::Kind::Any);
    QVERIFY(e.goal[1].open_to && !e.goal[1].bounded_from);
    QCOMPARE(e.goal[1].rhs_series, std::string("min_distance.d_T"));
    QVERIFY(e.goal[2].kind == GoalClause::Kind::At);
    QCOMPARE(e.goal[2].from, 3.0);
    QCOMPARE(e.goal[2].cmp.op, std::string(">="));
    QVERIFY(e.score && e.score->log);
    QCOMPARE(e.preset, std::string("obstacle_wheelchair"));
    QCOMPARE(e.solution.size(), size_t(2));
    QCOMPARE(e.solution[1].second, std::string("[0.2, 0.4]"));
    QCOMPARE(findExercise(l, "2"), 1);
    QCOMPARE(findExercise(l, "SECOND"), 1);
    QCOMPARE(findExercise(l, "3"), -1);
    QCOMPARE(findExercise(l, "third"), -1);
    // The lesson's reader sees the label, the task and the goal, never the block.
    const std::string shown = showExercises(text);
    QVERIFY(shown.find("```") == std::string::npos);
    QVERIFY(shown.find("**Exercise 2: second.**") != std::string::npos);
    QVERIFY(shown.find("solution") == std::string::npos);
    // Every preset loads against its own scene.
    const Scene s = preset("obstacle_wheelchair");
    QCOMPARE(problem(text, &s), std::string());
  }

  void badGoalsNameFileExerciseAndField() {
    const Scene s = preset("obstacle_wheelchair");
    const Scene one_arm = preset("sns_example");
    struct Case {
      std::string body, where, why;
      const Scene* scene = nullptr;
    };
    const std::vector<Case> cases = {
        {"label: b\ntask: t\nhint: h\n", "exercise 2 (b): goal", "missing"},
        {"label: b\ntask: t\ngoal: max_path_error < 1e-3\nhint: h\ncolour: red\n", "exercise 2 (b)", "unknown field \"colour\""},
        {"label: b\ntask: t\ngoal: max_path_error < x\nhint: h\n", "exercise 2 (b): goal", "\"x\" is not a number"},
        {"label: b\ntask: t\ngoal: max_path_error\nhint: h\n", "exercise 2 (b): goal", "expected a comparison"},
        {"label: b\ntask: t\ngoal: all t in [3, 1]: path_error < 1\nhint: h\n", "exercise 2 (b): goal", "ends before it begins"},
        {"label: b\ntask: t\ngoal: all s < 2: path_error < 1\nhint: h\n", "exercise 2 (b): goal", "window over t"},
        {"label: b\ntask: t\ngoal: all t < soon: path_error < 1\nhint: h\n", "exercise 2 (b): goal", "not a time"},
        {"label: b\ntask: t\ngoal: any t path_error < 1\nhint: h\n", "exercise 2 (b): goal", "expected ':'"},
        {"label: b\ntask: t\ngoal: max_path_error < 1 and\nhint: h\n", "exercise 2 (b): goal", "empty clause"},
        {"label: b\ntask: t\ngoal: c1.max_path_error < 1\nhint: h\n", "exercise 2 (b): goal", "own run"},
        {"label: b\ntask: t\ngoal: all t: scale = min_distance.d_T\nhint: h\n", "exercise 2 (b): goal", "not ="},
        {"label: b\ntask: t\ngoal: x < 1\nhint: h\nscore: x from 1 to 1\n", "exercise 2 (b): score", "must differ"},
        {"label: b\ntask: t\ngoal: x < 1\nhint: h\nscore: x from 0 to 1 log\n", "exercise 2 (b): score", "above 0"},
        {"label: b\ntask: t\ngoal: x < 1\nhint: h\nsolution: tasks[2].enabled\n", "exercise 2 (b): solution", "PATH=VALUE"},
        {"label: first\ntask: t\ngoal: x < 1\nhint: h\n", "exercise 2 (first): label", "another exercise"},
        {"label: b\ntask: t\ngoal: max_path_eror < 1\nhint: h\n", "exercise 2 (b): goal: \"max_path_eror < 1\"",
         "unknown metric \"max_path_eror\"", &s},
        {"label: b\ntask: t\ngoal: max_q_C1 < 1\nhint: h\n", "exercise 2 (b): goal", "no joint C1", &s},
        {"label: b\ntask: t\ngoal: all t: path < 1\nhint: h\n", "exercise 2 (b): goal", "no per-sample quantity \"path\"", &s},
        {"label: b\ntask: t\ngoal: all t: joint_positions < 1\nhint: h\n", "exercise 2 (b): goal", "several series", &s},
        {"label: b\ntask: t\ngoal: all t: joint_positions.A9 < 1\nhint: h\n", "exercise 2 (b): goal", "no series \"A9\"", &s},
        {"label: b\ntask: t\ngoal: all t: relative_error.position < 1\nhint: h\n", "exercise 2 (b): goal",
         "does not apply", &one_arm},
        {"label: b\ntask: t\ngoal: max_path_error < 1\nhint: h\nscore: speed from 0 to 1\n", "exercise 2 (b): score",
         "unknown metric \"speed\"", &s},
    };
    for (const Case& c : cases) {
      const std::string msg = problem(block(kGood) + block(c.body), c.scene);
      QVERIFY2(msg.find("lesson.md: " + c.where) == 0 && msg.find(c.why) != std::string::npos,
               (c.body + " -> " + msg).c_str());
    }
    const std::string open = problem("```exercise\nlabel: x\n");
    QVERIFY2(open.find("lesson.md: exercise 1: block opened") == 0, open.c_str());
  }

  void clauseVerdictsAsTheRunGoes() {
    Scene s = preset("obstacle_wheelchair");
    s.dt = 0.1;
    s.duration = 4;
    // Path error 0.01 t: crosses 0.02 at t = 2.
    auto ramp = [](double t) { return 0.01 * t; };
    const Exercise all = one("all t <= 3: path_error < 0.025");
    const Exercise any = one("any t in [1, 3]: path_error > 0.015");
    const Exercise at = one("at t = 2: path_error < 0.0205");
    const Exercise metric = one("max_path_error < 0.05");
    Metrics m{{"max_path_error", 0.04}};
    // Nothing recorded: not started.
    QVERIFY(evaluateExercise(all, s, {}, m, false).state == ExerciseState::NotStarted);
    // Up to t = 1 s: every clause still open.
    const std::vector<Sample> early = run(11, 0.1, ramp);
    for (const Exercise* e : {&all, &any, &at, &metric}) {
      const ExerciseResult r = evaluateExercise(*e, s, early, m, false);
      QVERIFY(r.state == ExerciseState::NotYet && !r.decided);
      QVERIFY(r.clauses[0].state == ClauseResult::State::Pending);
    }
    // The measured value so far: max of path_error over [0, 1] = 0.01.
    QCOMPARE(evaluateExercise(all, s, early, m, false).clauses[0].measured, 0.01);
    // Up to t = 2.4 s: "any" met at the first sample above 0.015 (t = 1.6), "at" decided at 2.
    const std::vector<Sample> mid = run(25, 0.1, ramp);
    const ExerciseResult ra = evaluateExercise(any, s, mid, m, false);
    QVERIFY(ra.state == ExerciseState::Reached);
    QCOMPARE(ra.t_reached, mid[16].t);
    QVERIFY(evaluateExercise(at, s, mid, m, false).state == ExerciseState::Reached);
    QVERIFY(!evaluateExercise(all, s, mid, m, false).decided);  // window open to t = 3
    // To t = 4: "all" is broken at t = 2.5 (0.025 is not < 0.025); max over [0, 3] = 0.03.
    const std::vector<Sample> full = run(41, 0.1, ramp);
    const ExerciseResult rl = evaluateExercise(all, s, full, m, true);
    QVERIFY(rl.state == ExerciseState::NotYet && rl.decided);
    QCOMPARE(rl.clauses[0].t, full[25].t);
    QVERIFY(std::abs(rl.clauses[0].measured - 0.03) < 1e-12);
    QVERIFY2(rl.clauses[0].line().find("max of path_error over t in [0, 3] s = 0.03") != std::string::npos,
             rl.clauses[0].line().c_str());
    // A metric clause is decided when the run is finished.
    const ExerciseResult rm = evaluateExercise(metric, s, full, m, true);
    QVERIFY(rm.state == ExerciseState::Reached);
    QCOMPARE(rm.t_reached, full.back().t);
    QVERIFY(evaluateExercise(metric, s, full, Metrics{{"max_path_error", 0.06}}, true).state == ExerciseState::NotYet);
    // An absent metric is not measured, never met.
    const ExerciseResult ru = evaluateExercise(metric, s, full, Metrics{}, true);
    QVERIFY(ru.state == ExerciseState::NotYet && ru.decided && !ru.clauses[0].known);
    // "and": reached when both are, at the later instant.
    const ExerciseResult rb = evaluateExercise(one("any t: path_error > 0.015 and at t = 3: path_error > 0"), s, full, m, true);
    QVERIFY(rb.state == ExerciseState::Reached);
    QVERIFY(std::abs(rb.t_reached - 3) < 1e-9);
    // Series against series: the margin is what is measured.
    const Exercise margin = one("any t: path_error > min_distance.d_T");
    const ExerciseResult rs = evaluateExercise(margin, s, full, m, true);
    QVERIFY(rs.state == ExerciseState::NotYet);
    QVERIFY(std::abs(rs.clauses[0].measured - (0.04 - s.findTask(TaskType::Obstacle)->threshold)) < 1e-12);
  }

  void scoresFollowTheirFormula() {
    Scene s = preset("obstacle_wheelchair");
    auto zero = [](double) { return 0.0; };
    const std::vector<Sample> full = run(11, 0.1, zero);
    const Exercise lin = one("max_path_error < 0.01", "max_path_error from 0.05 to 0.01");
    const ExerciseResult r = evaluateExercise(lin, s, full, Metrics{{"max_path_error", 0.02}}, true);
    QVERIFY(r.score && std::abs(*r.score - 75) < 1e-9);  // (0.02 - 0.05) / (0.01 - 0.05)
    QVERIFY2(r.score_line.find("score = (m - A) / (B - A), A = 0.05, B = 0.01") != std::string::npos, r.score_line.c_str());
    const Exercise lg = one("max_path_error < 0.01", "max_path_error from 0.1 to 0.001 log");
    QVERIFY(std::abs(*evaluateExercise(lg, s, full, Metrics{{"max_path_error", 0.01}}, true).score - 50) < 1e-9);
    QCOMPARE(*evaluateExercise(lg, s, full, Metrics{{"max_path_error", 1.0}}, true).score, 0.0);
    QCOMPARE(*evaluateExercise(lg, s, full, Metrics{{"max_path_error", 1e-6}}, true).score, 100.0);
    // How fast: the time the goal was reached; 0 % when it was not.
    const Exercise fast = one("at t = 0.5: path_error < 1", "t from 1 to 0");
    QVERIFY(std::abs(*evaluateExercise(fast, s, full, {}, true).score - 50) < 1e-9);
    const Exercise never = one("at t = 0.5: path_error > 1", "t from 1 to 0");
    QCOMPARE(*evaluateExercise(never, s, full, {}, true).score, 0.0);
  }

  void everyPresetsLessonHasExercisesThatLoad() {
    namespace fs = std::filesystem;
    std::set<std::string> lessons;
    for (const auto& f : fs::directory_iterator(DAL_SCENES_DIR)) {
      if (f.path().extension() != ".json") continue;
      const Scene s = loadScene(f.path().string()).scene;
      std::vector<Exercise> list;
      try {
        list = loadExercises(s);
      } catch (const Error& e) {
        QFAIL(e.what());
      }
      QVERIFY2(list.size() >= 2, s.name.c_str());
      lessons.insert(lessonPath(s));
      // Each exercise's preset uses this lesson.
      for (const Exercise& e : list) {
        QVERIFY2(!e.preset.empty() && !e.solution.empty(), e.label.c_str());
        QCOMPARE(lessonPath(preset(e.preset)), lessonPath(s));
      }
    }
    QCOMPARE(lessons.size(), size_t(12));
  }
};

QTEST_APPLESS_MAIN(TestExercise)
#include "test_exercise.moc"
