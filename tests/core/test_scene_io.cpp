// Scene file format: values read, every bad input named by file and JSON path, unknown
// keys warned about, parse(save(parse(x))) == parse(x) on every preset, --set overrides,
// and files that must be refused before parsing (too big, a directory, unreadable).
#include <QtTest>
#include <QTemporaryDir>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>

#include "core/io/scene_run.h"
#include "core/control/controller.h"
#include "core/control/task_table.h"
#include "core/io/atomic_file.h"
#include "core/io/robot_io.h"
#include "core/io/scene_io.h"
#include "core/io/scene_source.h"

using namespace dal;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kData = DAL_TEST_DATA_DIR;
const std::string kGood = kData + "/scene_good.json";
const std::string kBad = kData + "/scenes_bad";

std::string slurp(const std::string& path) { return readFile(path); }

json goodJson() { return json::parse(slurp(kGood)); }

// The error message of f(), or "" when it does not throw.
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// The value at a path of the override syntax in a JSON document (null if absent).
json at(const json& j, const std::string& path) {
  const json* cur = &j;
  size_t i = 0;
  while (i < path.size() && cur) {
    if (path[i] == '.') ++i;
    if (path[i] == '[') {
      const size_t close = path.find(']', i);
      const size_t k = std::stoul(path.substr(i + 1, close - i - 1));
      cur = cur->is_array() && k < cur->size() ? &(*cur)[k] : nullptr;
      i = close + 1;
    } else {
      size_t end = path.find_first_of(".[", i);
      if (end == std::string::npos) end = path.size();
      const std::string key = path.substr(i, end - i);
      cur = cur->is_object() && cur->contains(key) ? &(*cur)[key] : nullptr;
      i = end;
    }
  }
  return cur ? *cur : json();
}

// Which member of two scenes differs: a readable failure instead of "s1 == s2 is false".
std::string firstDifference(const Scene& a, const Scene& b) {
  if (a.arms.size() != b.arms.size()) return "number of arms";
  for (size_t i = 0; i < a.arms.size(); ++i) {
    const ArmSpec &x = a.arms[i], &y = b.arms[i];
    const std::string w = "arms[" + std::to_string(i) + "]";
    if (!(x.model == y.model)) return w + ".model";
    if (x.base.matrix() != y.base.matrix()) return w + ".base";
    if (x.q0 != y.q0) return w + ".q0";
    if (!(x == y)) return w + " (name, robot, orientation or overrides)";
  }
  if (a.tasks != b.tasks) return "tasks";
  if (a.obstacles != b.obstacles) return "obstacles";
  if (!(a.controller == b.controller)) return "controller";
  if (a.faults != b.faults) return "faults";
  if (a.expectations != b.expectations) return "expectations";
  if (a.object != b.object) return "object";
  return a == b ? "" : "name, texts, master or sim";
}

struct BadCase {
  const char* file;
  const char* expected;  // substring of the message (after "<file>: ")
};

// Every fixture in tests/data/scenes_bad and the problem it must be reported with.
const std::vector<BadCase>& badCases() {
  static const std::vector<BadCase> cases = {
      {"link_length", "arms[1].links[2].length must be > 0, got -0.5"},
      {"link_width", "arms[0].links[0].width must be > 0, got 0"},
      {"links_empty", "arms[0].links must have at least one link"},
      {"too_many_links", "arms[0].links has 13 links, at most 12 are supported"},
      {"links_on_robot_file", "arms[0].links: only an inline planar arm"},
      {"unknown_robot", "arms[0].robot: "},
      {"missing_links", "arms[0].links: required field is missing"},
      {"missing_q0", "arms[0].q0: required field is missing"},
      {"missing_name", "name: required field is missing"},
      {"q0_length", "arms[0].q0 has 2 values, the arm has 3 joints"},
      {"q0_outside_limits", "arms[0].q0[1] = 3.2 is outside [-1.7, 3.14]"},
      {"q0_type", "arms[0].q0[2] must be a number, got string"},
      {"orientation_word", "arms[0].orientation: \"fixed\" is not one of specified, free"},
      {"duplicate_arm_names", "arms[1].name: \"A\" is used by another arm"},
      {"joint_lower_gt_upper", "arms[0].joints[1]: lower 2 > upper 1"},
      {"joint_velocity_zero", "arms[0].joints[0].velocity must be > 0"},
      {"joint_overrides_too_many", "arms[0].joints has 4 entries, the arm has 3 links"},
      {"three_arms", "arms must have one or two arms, got 3"},
      {"no_arms", "arms must have one or two arms, got 0"},
      {"master_out_of_range", "master = 2 is not an arm (must be 0 or 1)"},
      {"master_not_integer", "master must be an integer, got 0.5"},
      {"object_radius", "object.radius must be > 0, got 0"},
      {"object_shape", "object.shape: \"triangle\" is not one of circle, box"},
      {"obstacle_radius", "obstacles[0].radius must be > 0, got -0.1"},
      {"obstacle_center_z", "obstacles[0].center: z = 0.5 in a planar scene"},
      {"obstacle_center_short", "obstacles[0].center must be [x, y] or [x, y, z]"},
      {"too_many_obstacles", "obstacles has 65 entries, at most 64 are allowed"},
      {"task_type", "tasks[0].type: \"relatve\" is not one of relative, absolute"},
      {"priority_zero", "tasks[0].priority must be >= 1, got 0"},
      {"gain_type", "tasks[0].gain must be a number, got string"},
      {"gain_negative", "tasks[1].gain must be >= 0, got -1"},
      {"relative_target_size", "tasks[0].target has 2 values, a planar relative pose has 3"},
      {"relative_one_arm", "tasks[0].type: a relative task needs two arms"},
      {"line_missing_to", "tasks[1].path.to: required field is missing"},
      {"line_speed_zero", "tasks[1].path.speed must be > 0, got 0"},
      {"absolute_without_path", "tasks[1].path: required field is missing"},
      {"hold_without_target", "tasks[1].path.to: required field is missing"},
      {"circle_period", "tasks[1].path.period must be > 0, got 0"},
      {"waypoint_times", "tasks[1].path.times[2] = 1: times must be strictly increasing"},
      {"waypoint_count", "tasks[1].path.times has 3 values for 2 points"},
      {"critical_joint_index", "tasks[2].joints[0].joint = 5 is out of range (arm 0 has joints 0..2)"},
      {"critical_arm_index", "tasks[2].joints[0].arm = 2 is not an arm"},
      {"critical_threshold_outside",
       "tasks[2].joints[0].threshold[0] = -2 is not inside the limit interval [-1.7, 3]"},
      {"critical_limit_order", "tasks[2].joints[0].limit: lower 1 must be < upper -1"},
      {"critical_limit_size", "tasks[2].joints[0].limit must be [lower, upper]"},
      {"critical_duplicate", "tasks[2].joints[1]: arm 0 joint 1 is listed twice"},
      {"objective_arm_index", "tasks[3].arms[1] = 3 is not an arm"},
      {"q_opt_size", "tasks[3].q_opt[0] has 2 values, arm 0 has 3 joints"},
      {"controller_solver", "controller.solver: \"magic\" is not one of pinv, dls, sns"},
      {"controller_damping", "controller.damping must be >= 0, got -0.1"},
      {"controller_bool", "controller.supervisor must be true or false, got string"},
      {"fault_joint", "faults[0].joint = 3 is out of range (arm 0 has joints 0..2)"},
      {"fault_arm", "faults[0].arm = -1 is not an arm"},
      {"fault_reduction", "faults[0].reduction must be in [0, 1], got 1.5"},
      {"fault_time", "faults[0].time must be >= 0, got -1"},
      {"dt_zero", "sim.dt must be > 0, got 0"},
      {"duration_negative", "sim.duration must be > 0, got -3"},
      {"dt_longer_than_duration", "sim.dt = 2 is longer than sim.duration = 1"},
      {"too_many_steps", "sim: duration / dt = 100000000 steps, at most 10000000"},
      {"expectation_order", "expectations.max_joint_speed: min 2 > max 1"},
      {"expectation_empty", "expectations.max_joint_speed: needs \"min\", \"max\" or both"},
      {"schema_version", "schema: \"dualarm-lab/scene/9\" is not supported"},
      {"integer_overflow", "faults[0].joint = 1099511627776 is out of range"},
      {"truncated", "not valid JSON: parse error at line"},
      {"nan_literal", "(NaN and Infinity are not JSON numbers)"},
      {"infinity_literal", "(NaN and Infinity are not JSON numbers)"},
      {"negative_infinity_literal", "(NaN and Infinity are not JSON numbers)"},
      {"number_overflow", "not valid JSON: number overflow"},
      {"nested_too_deep", "line 3, column 234: nested deeper than 200 levels"},
      {"not_json", "not valid JSON: parse error at line 1, column 2"},
      {"top_level_array", "the scene must be a JSON object, got array"},
      {"empty", "not valid JSON: parse error at line 1, column 1"},
  };
  return cases;
}

}  // namespace

class TestSceneIo : public QObject {
  Q_OBJECT

 private slots:
  // One headless run through core (issue 25.4): the file built with its overrides, run and
  // judged as a Simulation of the same scene is, its summary listing the overrides, its files
  // written; a bad override and a failing listener are errors naming the file, nothing written.
  void sceneRunIsTheSimulationsRun() {
    const std::string file = std::string(DAL_SCENES_DIR) + "/sns_example.json";
    double last_t = -1, seen_T = 0;
    int loaded = 0;
    RunListener l;
    l.loaded = [&](const LoadResult& lr) { loaded += lr.scene.name == "sns_example"; };
    l.progress = [&](double t, double T) { last_t = t, seen_T = T; };
    const SceneRun run = runSceneFile(file, {{"tasks[0].gain", "5"}, {"sim.duration", "0.5"}}, l);
    QCOMPARE(loaded, 1);
    QCOMPARE(seen_T, 0.5);
    QVERIFY(last_t > 0 && last_t <= 0.5);
    Scene s = loadScene(file).scene;
    s.tasks[0].gain = 5;
    s.duration = 0.5;
    Simulation direct(s);
    direct.run();
    QCOMPARE(run.sim->samples().size(), direct.samples().size());
    for (const auto& [k, v] : evaluateRun(s, direct).metrics)
      if (k != "wall_time_s") QVERIFY2(run.result.metrics.at(k) == v || (std::isnan(v) && std::isnan(run.result.metrics.at(k))), k.c_str());
    const auto j = runSummaryJson(run);
    QCOMPARE(QString::fromStdString(j["overrides"].dump()), QString(R"(["tasks[0].gain=5","sim.duration=0.5"])"));
    QCOMPARE(j["steps"].get<long>(), static_cast<long>(run.sim->steps()));
    QTemporaryDir tmp;
    writeRunFiles(run, tmp.path().toStdString());
    QVERIFY(QFile::exists(tmp.filePath("trajectory.csv")) && QFile::exists(tmp.filePath("summary.json")));
    try {
      runSceneFile(file, {{"tasks[9].gain", "5"}});
      QFAIL("an override of a task the scene does not have was accepted");
    } catch (const Error& e) {
      QVERIFY2(std::string(e.what()).find("tasks[9]") != std::string::npos, e.what());
    }
    RunListener stop;
    stop.progress = [](double t, double) {
      if (t > 0.1) throw Error("stopped by the listener");
    };
    try {
      runSceneFile(file, {}, stop);
      QFAIL("the listener's error was lost");
    } catch (const Error& e) {
      const std::string w = e.what();
      QVERIFY2(w.find(file + ": run failed at t = ") == 0 && w.find("stopped by the listener") != std::string::npos, e.what());
    }
  }

  void goodSceneValues() {
    const LoadResult r = loadScene(kGood);
    QVERIFY2(r.warnings.empty(), r.warnings.empty() ? "" : r.warnings[0].c_str());
    const Scene& s = r.scene;
    QCOMPARE(s.name, std::string("io_test_dual_planar"));
    QCOMPARE(s.lesson, std::string("relative_jacobian"));
    QCOMPARE(s.notes.size(), size_t(1));
    QCOMPARE(s.arms.size(), size_t(2));
    QCOMPARE(s.space(), Space::Planar);
    QCOMPARE(s.dof(), 6);
    QCOMPARE(s.master, 1);

    const ArmSpec& A = s.arms[0];
    QCOMPARE(A.robot, std::string("planar"));
    QCOMPARE(A.model.dof(), 3);
    QCOMPARE(A.model.dh[1].a, 0.8);
    QCOMPARE(A.model.link_width, (std::vector<double>{0.04, 0.05, 0.03}));
    QVERIFY(A.orientation_specified);
    QVERIFY(!s.arms[1].orientation_specified);
    // Joint entries are 0-based: entry 1 limits the second joint only.
    QVERIFY(std::isinf(A.model.joints[0].lower) && std::isinf(A.model.joints[0].velocity));
    QCOMPARE(A.model.joints[1].lower, -1.7);
    QCOMPARE(A.model.joints[1].upper, 3.14);
    QCOMPARE(A.model.joints[2].velocity, 1.5);
    QVERIFY(A.joint_overrides.empty());  // planar: the model holds the limits
    QVERIFY(A.base.isApprox(planarPose(0, 0, 0.1)));
    QCOMPARE(A.q0, (std::vector<double>{M_PI / 4, -0.5, 0.2}));
    QVERIFY(s.arms[1].base.isApprox(planarPose(3, 0, M_PI)));

    QVERIFY(s.object && s.object->shape == Shape::Box);
    QCOMPARE(s.object->width, 0.4);
    QCOMPARE(s.obstacles.size(), size_t(2));
    QCOMPARE(s.obstacles[0].name, std::string("bottle"));
    QCOMPARE(s.obstacles[0].center, Vec3(1.5, 2.1, 0));  // [x, y] gets z = 0
    QVERIFY(!s.obstacles[0].movable);
    QCOMPARE(s.obstacles[1].shape, Shape::Box);
    QVERIFY(s.obstacles[1].movable);
    QCOMPARE(s.obstacles[1].density, 2.5);
    QCOMPARE(s.obstacles[1].angle, 0.3);

    QCOMPARE(s.tasks.size(), size_t(6));
    QCOMPARE(s.tasks[0].type, TaskType::Relative);
    QVERIFY(s.tasks[0].relative_from_initial);
    QCOMPARE(s.tasks[0].gain, 10.0);
    const Path& p = s.tasks[1].path;
    QCOMPARE(p.kind, Path::Kind::Line);
    QCOMPARE(p.from, Vec3(1.0, 1.5, 0));
    QCOMPARE(p.to, Vec3(2.0, 1.5, 0));
    QCOMPARE(p.speed, 0.1);
    QCOMPARE(p.start_time, 0.5);
    QCOMPARE(s.tasks[2].type, TaskType::Obstacle);
    QCOMPARE(s.tasks[2].threshold, 0.25);
    QCOMPARE(s.tasks[2].arms, std::vector<int>{0});
    const TaskSpec& jl = s.tasks[3];
    QCOMPARE(jl.type, TaskType::JointLimits);
    QVERIFY(!jl.enabled);
    QCOMPARE(jl.gain, 1.0);  // default
    QCOMPARE(jl.rule, LimitRule::Identity);
    QCOMPARE(jl.joints.size(), size_t(1));
    QCOMPARE(jl.joints[0].joint, 1);
    QCOMPARE(jl.joints[0].limit_upper, 3.0);
    QCOMPARE(jl.joints[0].threshold_lower, -1.5);
    QCOMPARE(jl.joints[0].h, 20.0);
    QCOMPARE(jl.joints[0].k, 10.0);
    QCOMPARE(s.tasks[4].type, TaskType::Manipulability);
    QVERIFY(s.tasks[4].arms.empty());
    QCOMPARE(s.tasks[5].q_opt.size(), size_t(2));
    QCOMPARE(s.tasks[5].q_opt[0][1], M_PI / 2);
    QVERIFY(s.tasks[5].q_opt[1].empty());

    const ControllerSpec& c = s.controller;
    QCOMPARE(c.solver, Solver::SNS);
    QCOMPARE(c.damping, 0.05);
    QCOMPARE(c.rank_tolerance, 1e-8);
    QCOMPARE(c.hierarchy, Hierarchy::Recursive);
    QCOMPARE(c.wrench, Wrench::Identity);
    QVERIFY(c.supervisor && c.hand_back && !c.fault_gain_off && c.fault_column_always);
    QCOMPARE(c.redundancy, Redundancy::Coupled);

    QCOMPARE(s.faults.size(), size_t(2));
    QCOMPARE(s.faults[0].reduction, 0.8);
    QCOMPARE(s.faults[1].kind, FaultSpec::Kind::Locked);
    QCOMPARE(s.faults[1].joint, 2);
    QCOMPARE(s.dt, 0.002);
    QCOMPARE(s.duration, 12.0);
    QCOMPARE(s.expectations.size(), size_t(2));
    QCOMPARE(s.expectations[0].metric, std::string("max_relative_position_error"));
    QCOMPARE(*s.expectations[0].max, 1e-4);
    QVERIFY(!s.expectations[0].min);
    QCOMPARE(*s.expectations[1].min, 0.0);
  }

  void badFixture_data() {
    QTest::addColumn<QString>("file");
    QTest::addColumn<QString>("expected");
    for (const BadCase& c : badCases())
      QTest::newRow(c.file) << QString::fromStdString(kBad + "/" + c.file + ".json")
                            << QString::fromUtf8(c.expected);
  }
  void badFixture() {
    QFETCH(QString, file);
    QFETCH(QString, expected);
    const std::string path = file.toStdString();
    const std::string msg = errorOf([&] { loadScene(path); });
    QVERIFY2(!msg.empty(), "no error");
    QVERIFY2(msg.rfind(path + ": ", 0) == 0, msg.c_str());  // "<source>: ..."
    QVERIFY2(msg.find(expected.toStdString()) != std::string::npos, msg.c_str());
  }

  // Each fixture file is in the table above, so none is silently untested.
  void everyFixtureIsChecked() {
    std::set<std::string> listed;
    for (const BadCase& c : badCases()) listed.insert(c.file);
    int files = 0;
    for (const auto& e : fs::directory_iterator(kBad)) {
      if (e.path().extension() != ".json") continue;
      ++files;
      QVERIFY2(listed.count(e.path().stem().string()), e.path().c_str());
    }
    QCOMPARE(files, static_cast<int>(listed.size()));
  }

  void unknownKeyWarns_data() {
    QTest::addColumn<QString>("path");
    QTest::addColumn<QString>("expected");
    QTest::newRow("task typo") << "tasks[1].gian" << "tasks[1].gian: unknown key (ignored)";
    QTest::newRow("top level") << "colour" << "colour: unknown key (ignored)";
    QTest::newRow("link") << "arms[0].links[0].lenght" << "arms[0].links[0].lenght: unknown key";
    QTest::newRow("base") << "arms[1].base.z" << "arms[1].base.z: unknown key";
    QTest::newRow("joint override") << "arms[0].joints[1].lowr" << "arms[0].joints[1].lowr: unknown key";
    QTest::newRow("controller") << "controller.dampng" << "controller.dampng: unknown key";
    QTest::newRow("path") << "tasks[1].path.sped" << "tasks[1].path.sped: unknown key";
    QTest::newRow("critical joint") << "tasks[3].joints[0].beta" << "tasks[3].joints[0].beta: unknown key";
    QTest::newRow("sim") << "sim.steps" << "sim.steps: unknown key";
    QTest::newRow("expectation")
        << "expectations.max_relative_position_error.avg"
        << "expectations.max_relative_position_error.avg: unknown key";
    QTest::newRow("other task's key")
        << "tasks[0].path" << "tasks[0].path: not used by a relative task (ignored)";
    QTest::newRow("locked fault")
        << "faults[1].reduction" << "faults[1].reduction: not used by a locked fault";
    QTest::newRow("circle obstacle")
        << "obstacles[0].width" << "obstacles[0].width: not used by a circle";
    QTest::newRow("planar base")
        << "arms[0].base.rpy" << "arms[0].base.rpy: not used by a planar arm's base";
  }
  void unknownKeyWarns() {
    QFETCH(QString, path);
    QFETCH(QString, expected);
    json j = goodJson();
    // Put the stray key in place by hand (applyOverride would refuse it).
    const std::string p = path.toStdString();
    const size_t dot = p.find_last_of('.');
    const std::string parent = dot == std::string::npos ? "" : p.substr(0, dot);
    const std::string key = dot == std::string::npos ? p : p.substr(dot + 1);
    json* obj = &j;
    if (!parent.empty()) obj = &j[json::json_pointer(
        "/" + QString::fromStdString(parent).replace(".", "/").replace("[", "/").remove("]").toStdString())];
    QVERIFY(obj->is_object());
    (*obj)[key] = 0.5;  // numeric, so only the key itself can be wrong
    const LoadResult r = parseSceneJson(j, "mem.json");
    QCOMPARE(r.warnings.size(), size_t(1));
    QVERIFY2(r.warnings[0].rfind("mem.json: ", 0) == 0, r.warnings[0].c_str());
    QVERIFY2(r.warnings[0].find(expected.toStdString()) != std::string::npos, r.warnings[0].c_str());
    // The ignored key changed nothing.
    QVERIFY(r.scene == loadScene(kGood).scene);
  }

  void duplicateKeyWarns() {
    std::string text = slurp(kGood);
    // A second "gain" in tasks[1] and a second "dt" in sim.
    text.replace(text.find("\"gain\": 5,"), 10, "\"gain\": 5, \"gain\": 7,");
    text.replace(text.find("\"dt\": 0.002"), 11, "\"dt\": 0.002, \"dt\": 0.004");
    const LoadResult r = parseScene(text, "dup.json");
    QCOMPARE(r.warnings.size(), size_t(2));
    QCOMPARE(QString::fromStdString(r.warnings[0]),
             QString("dup.json: tasks[1].gain: duplicate key (the last value is used)"));
    QCOMPARE(QString::fromStdString(r.warnings[1]),
             QString("dup.json: sim.dt: duplicate key (the last value is used)"));
    QCOMPARE(r.scene.tasks[1].gain, 7.0);
    QCOMPARE(r.scene.dt, 0.004);
    // The JSON step alone (headless: text -> JSON -> overrides -> scene) reports them too.
    std::vector<std::string> w;
    const json j = parseSceneText(text, "dup.json", &w);
    QCOMPARE(w, r.warnings);
    QCOMPARE(j["sim"]["dt"], json(0.004));
    QVERIFY(errorOf([] { parseSceneText("{\"a\": NaN}", "n.json"); })
                .rfind("n.json: not valid JSON: parse error at line 1, column 7", 0) == 0);
  }

  // The headless start (readSceneSource, then overrides, then the parse) warns about keys
  // written twice as the window's parseScene does, whichever way it builds its scenes.
  void headlessStartWarnsAboutDuplicateKeys() {
    std::string text = slurp(kGood);
    text.replace(text.find("\"dt\": 0.002"), 11, "\"dt\": 0.002, \"dt\": 0.004");
    const std::string path = (std::filesystem::temp_directory_path() / "dal_dup_scene.json").string();
    { std::ofstream(path) << text; }
    const SceneSource src = readSceneSource(path);
    const std::string expected = path + ": sim.dt: duplicate key (the last value is used)";
    QCOMPARE(src.warnings, std::vector<std::string>{expected});
    const LoadResult built = buildScene(src, {{"controller.damping", "0.02"}});
    QCOMPARE(built.warnings, parseScene(text, path).warnings);
    QCOMPARE(built.scene.dt, 0.004);
    std::vector<std::string> sweep_warnings;
    sweepScenes(src, {}, {{"controller.damping", {"0.01", "0.02"}}}, {{0}, {1}}, &sweep_warnings);
    QCOMPARE(sweep_warnings, std::vector<std::string>{expected});
    std::filesystem::remove(path);
  }

  void missingSchemaWarns() {
    json j = goodJson();
    j.erase("schema");
    const LoadResult r = parseSceneJson(j, "mem.json");
    QCOMPARE(r.warnings.size(), size_t(1));
    QVERIFY(r.warnings[0].find("schema: missing") != std::string::npos);
  }

  // A scene's suggested comparisons (issue 15): read, written, applied, and checked at load.
  void comparisons() {
    json j = goodJson();
    j["comparisons"] = json::parse(R"([
      {"label": "obstacle task off", "set": ["tasks[2].enabled=false", "controller.solver=pinv"],
       "expectations": {"contacts": {"min": 1}}},
      {"label": "fault later", "set": ["faults[0].time=6"]}])");
    const Scene s = parseSceneJson(j, "mem.json").scene;
    QCOMPARE(s.comparisons.size(), size_t(2));
    const Comparison& off = s.comparisons[0];
    QCOMPARE(off.label, std::string("obstacle task off"));
    QCOMPARE(off.set.size(), size_t(2));
    QCOMPARE(off.set[1].first, std::string("controller.solver"));
    QCOMPARE(off.set[1].second, std::string("pinv"));
    QVERIFY(off.expectations && off.expectations->size() == 1);
    QVERIFY(!s.comparisons[1].expectations);
    QCOMPARE(overridesLabel(off.set), std::string("tasks[2].enabled=false, controller.solver=pinv"));
    QCOMPARE(overridesLabel({{"expectations.contacts.min", "1"}, {"sim.dt", "0.002"}}),
             std::string("sim.dt=0.002"));

    const Scene b = variantOf(s, off, "mem.json");
    QVERIFY(!b.tasks[2].enabled);
    QVERIFY(b.controller.solver == Solver::Pinv);
    QVERIFY(b.comparisons.empty());
    QCOMPARE(b.expectations.size(), size_t(1));
    QCOMPARE(b.expectations[0].metric, std::string("contacts"));
    // Nothing else changes.
    Scene back = b;
    back.tasks[2].enabled = s.tasks[2].enabled;
    back.controller.solver = s.controller.solver;
    back.expectations = s.expectations;
    back.comparisons = s.comparisons;
    QVERIFY2(back == s, firstDifference(back, s).c_str());
    const Scene later = variantOf(s, s.comparisons[1], "mem.json");
    QCOMPARE(later.faults[0].time, 6.0);
    QVERIFY(later.expectations == s.expectations);  // none given: the scene's own

    const Scene again = parseScene(sceneToJson(s), "written").scene;
    QVERIFY(again == s);
  }

  // A scene's suggested sweeps (issue 23): read, written back, left out of variants, and a
  // path the scene lacks warned about at load.
  void sweeps() {
    json j = goodJson();
    j["sweeps"] = json::parse(R"([
      {"label": "fault time", "vary": ["faults[0].time=1,2,3", "tasks[1].path.from=[1.0,1.5],[1.1,1.5]"], "metric": "fault_r_*"},
      {"label": "gain only", "vary": ["tasks[0].gain=1,2"]}])");
    const LoadResult r = parseSceneJson(j, "mem.json");
    QVERIFY2(r.warnings.empty(), r.warnings.empty() ? "" : r.warnings[0].c_str());
    const Scene& s = r.scene;
    QCOMPARE(s.sweeps.size(), size_t(2));
    QCOMPARE(s.sweeps[0].axes.size(), size_t(2));
    QCOMPARE(s.sweeps[0].axes[0].path, std::string("faults[0].time"));
    QCOMPARE(s.sweeps[0].axes[0].values, (std::vector<std::string>{"1", "2", "3"}));
    QCOMPARE(s.sweeps[0].axes[1].values, (std::vector<std::string>{"[1.0,1.5]", "[1.1,1.5]"}));
    QCOMPARE(s.sweeps[0].metric, std::string("fault_r_*"));
    QCOMPARE(s.sweeps[1].metric, std::string("final_r_*"));  // the default
    QVERIFY(parseScene(sceneToJson(s), "written").scene == s);
    QVERIFY(variantOf(s, {"x", {{"sim.dt", "0.002"}}, {}}, "mem.json").sweeps.empty());

    j["sweeps"] = json::parse(R"([{"label": "x", "vary": ["tasks[9].gain=1,2"]}])");
    const LoadResult w = parseSceneJson(j, "mem.json");
    QCOMPARE(w.warnings.size(), size_t(1));
    QVERIFY2(w.warnings[0].find("sweeps[0] (\"x\"): sweeps[0].vary tasks[9].gain") != std::string::npos, w.warnings[0].c_str());
    QCOMPARE(w.scene.sweeps.size(), size_t(1));  // kept as written
  }

  void badSweepsNameThePath_data() {
    QTest::addColumn<QString>("sweeps");
    QTest::addColumn<QString>("expected");
    QTest::newRow("not PATH=LIST") << R"([{"label": "x", "vary": ["tasks[0].gain"]}])"
                                   << "sweeps[0].vary[0]: \"tasks[0].gain\" is not PATH=v1,v2,...";
    QTest::newRow("empty value") << R"([{"label": "x", "vary": ["tasks[0].gain=1,,2"]}])"
                                 << "sweeps[0].vary[0]: tasks[0].gain: empty value";
    QTest::newRow("no label") << R"([{"vary": ["tasks[0].gain=1"]}])" << "sweeps[0].label: required";
    QTest::newRow("nothing varied") << R"([{"label": "x", "vary": []}])" << "sweeps[0].vary: a sweep varies one to three";
    QTest::newRow("four axes") << R"([{"label": "x", "vary": ["sim.dt=1", "sim.dt=1", "sim.dt=1", "sim.dt=1"]}])"
                               << "sweeps[0].vary: a sweep varies one to three";
    QTest::newRow("twice") << R"([{"label": "x", "vary": ["tasks[0].gain=1"]}, {"label": "x", "vary": ["tasks[0].gain=2"]}])"
                           << "sweeps[1].label: \"x\" is used twice";
    QTest::newRow("unknown key") << R"([{"label": "x", "vary": ["tasks[0].gain=1"], "plot": "s"}])" << "sweeps[0].plot: unknown key";
  }
  void badSweepsNameThePath() {
    QFETCH(QString, sweeps);
    QFETCH(QString, expected);
    json j = goodJson();
    j["sweeps"] = json::parse(sweeps.toStdString());
    LoadResult r;
    const std::string msg = errorOf([&] { r = parseSceneJson(j, "mem.json"); });
    // An unknown key is a warning in this format, not an error.
    std::string all = msg;
    for (const std::string& w : r.warnings) all += "\n" + w;
    QVERIFY2(all.find(expected.toStdString()) != std::string::npos, all.c_str());
  }

  void badComparisonsNameThePath_data() {
    QTest::addColumn<QString>("comparisons");
    QTest::addColumn<QString>("expected");
    QTest::newRow("not PATH=VALUE") << R"([{"label": "x", "set": ["tasks[0].gain"]}])"
                                    << "comparisons[0].set[0]: \"tasks[0].gain\" is not PATH=VALUE";
    QTest::newRow("no label") << R"([{"set": ["tasks[0].gain=1"]}])" << "comparisons[0].label: required";
    QTest::newRow("empty set") << R"([{"label": "x", "set": []}])" << "comparisons[0].set: a comparison needs";
    QTest::newRow("twice") << R"([{"label": "x", "set": ["tasks[0].gain=1"]}, {"label": "x", "set": ["tasks[0].gain=2"]}])"
                           << "comparisons[1].label: \"x\" is used twice";
    QTest::newRow("bad expectation") << R"([{"label": "x", "set": ["tasks[0].gain=1"], "expectations": {"contacts": {}}}])"
                                     << "comparisons[0].expectations.contacts: needs";
  }
  void badComparisonsNameThePath() {
    QFETCH(QString, comparisons);
    QFETCH(QString, expected);
    json j = goodJson();
    j["comparisons"] = json::parse(comparisons.toStdString());
    const std::string msg = errorOf([&] { parseSceneJson(j, "mem.json"); });
    QVERIFY2(msg.rfind("mem.json: ", 0) == 0, msg.c_str());
    QVERIFY2(msg.find(expected.toStdString()) != std::string::npos, msg.c_str());
  }

  // Overrides that cannot make a variant of this scene (an index it lacks, a bad value, a
  // key it does not know) do not stop the file opening: a warning names the comparison and
  // the path, the comparison is kept as written (the writer gives it back, the numbers of
  // the others stay), comparisonProblem says why, and asking for it fails naming the path.
  void comparisonsThatCannotRunAreKeptAndNamed_data() {
    QTest::addColumn<QString>("comparisons");
    QTest::addColumn<int>("bad");
    QTest::addColumn<QString>("expected");
    QTest::newRow("no such task") << R"([{"label": "x", "set": ["tasks[9].enabled=false"]}])" << 0
                                  << "comparisons[0] (\"x\"): comparisons[0].set tasks[9].enabled: tasks[9] does not exist";
    QTest::newRow("bad value") << R"([{"label": "x", "set": ["tasks[0].gain=1"]}, {"label": "y", "set": ["controller.solver=fastest"]}])"
                               << 1 << "comparisons[1] (\"y\"): controller.solver: \"fastest\" is not one of";
    QTest::newRow("unknown key") << R"([{"label": "x", "set": ["controller.dampng=1"]}])" << 0
                                 << "controller.dampng: unknown key";
    QTest::newRow("waypoint an edit took away")
        << R"([{"label": "x", "set": ["tasks[1].path.points[5]=[0.1, 0.2]"]}])" << 0 << "tasks[1].path.points does not exist";
  }
  void comparisonsThatCannotRunAreKeptAndNamed() {
    QFETCH(QString, comparisons);
    QFETCH(int, bad);
    QFETCH(QString, expected);
    json j = goodJson();
    j["comparisons"] = json::parse(comparisons.toStdString());
    const LoadResult r = parseSceneJson(j, "mem.json");
    QCOMPARE(r.scene.comparisons.size(), j["comparisons"].size());
    std::string warned;
    for (const std::string& w : r.warnings)
      if (w.find("comparisons[" + std::to_string(bad) + "]") != std::string::npos) warned = w;
    QVERIFY2(warned.find(expected.toStdString()) != std::string::npos, warned.c_str());
    QVERIFY2(warned.find("kept in the file") != std::string::npos, warned.c_str());
    const Comparison& k = r.scene.comparisons[bad];
    QVERIFY(!comparisonProblem(r.scene, k).empty());
    for (size_t i = 0; i < r.scene.comparisons.size(); ++i)
      if (static_cast<int>(i) != bad) QVERIFY(comparisonProblem(r.scene, r.scene.comparisons[i]).empty());
    const std::string why = errorOf([&] { variantOf(r.scene, k, "mem"); });  // asking for it
    QVERIFY2(why.find(k.set[0].first) != std::string::npos, why.c_str());
    // Written back as it was read: nothing of the file is lost.
    const LoadResult back = parseScene(sceneToJson(r.scene), "written");
    QVERIFY2(back.scene == r.scene, firstDifference(back.scene, r.scene).c_str());
  }

  void roundTrip_data() {
    QTest::addColumn<QString>("file");
    QTest::newRow("scene_good") << QString::fromStdString(kGood);
    if (fs::is_directory(DAL_SCENES_DIR)) {
      std::vector<std::string> files;
      for (const auto& e : fs::directory_iterator(DAL_SCENES_DIR))
        if (e.path().extension() == ".json") files.push_back(e.path().string());
      std::sort(files.begin(), files.end());
      for (const auto& f : files)
        QTest::newRow(fs::path(f).filename().c_str()) << QString::fromStdString(f);
    }
  }
  void roundTrip() {
    QFETCH(QString, file);
    LoadResult first;
    try {
      first = loadScene(file.toStdString());
    } catch (const Error& e) {
      // Presets are checked for loading by the scene suite; here only round trips count.
      QSKIP(e.what());
    }
    const std::string text = sceneToJson(first.scene);
    const LoadResult second = parseScene(text, "written");
    QVERIFY2(second.warnings.empty(), second.warnings.empty() ? "" : second.warnings[0].c_str());
    QVERIFY2(second.scene == first.scene, firstDifference(second.scene, first.scene).c_str());
    QCOMPARE(sceneToJson(second.scene), text);  // writing is stable

    // Through a real file too.
    QTemporaryDir dir;
    const std::string out = dir.path().toStdString() + "/copy.json";
    saveScene(first.scene, out);
    QVERIFY(loadScene(out).scene == first.scene);
  }

  // The task table (core/control/task_table.h) is what the reader, the writer, the
  // controller and the task panel read: every entry is found by its word, is written with
  // it, reads back to the same task, and builds a level the controller can step.
  void everyTaskTypeFromTheTable() {
    const Scene good = loadScene(kGood).scene;
    QCOMPARE(taskKinds().size(), kTaskTypeCount);
    std::set<std::string_view> words;
    for (const TaskKind& kind : taskKinds()) {
      QVERIFY(words.insert(kind.word).second);
      QCOMPARE(taskKindByWord(kind.word), &kind);
      QCOMPARE(&taskKind(kind.type), &kind);
      QVERIFY(!kind.label.empty() && !kind.equation.empty());
      QVERIFY2(kind.equation.find('(') != std::string_view::npos, "the equation cites the thesis");

      Scene s = good;
      TaskSpec t;
      t.type = kind.type;
      t.priority = 9;  // a level of its own, below the scene's
      t.gain = 0.25;
      if (kind.type == TaskType::Absolute) t.path = s.findTask(TaskType::Absolute)->path;
      s.tasks.push_back(t);
      const std::string text = sceneToJson(s);
      QVERIFY2(text.find("\"type\": \"" + std::string(kind.word) + "\"") != std::string::npos, text.c_str());
      const LoadResult back = parseScene(text, "written");
      QVERIFY2(back.scene == s, firstDifference(back.scene, s).c_str());

      std::vector<double> q;
      for (const auto& a : s.arms) q.insert(q.end(), a.q0.begin(), a.q0.end());
      Controller ctl(s, q.data());
      ControlInput in;
      in.q = q.data();
      StepReport out;
      ctl.step(in, out);
      QVERIFY2(out.dq.allFinite(), kind.word.data());
      const LevelReport& last = out.level[out.levels - 1];
      QCOMPARE(last.priority, 9);
      QVERIFY(last.tasks & (1u << static_cast<unsigned>(kind.type)));
      // rows() bounds what the level stacks (the absolute task's slave rows may only bound
      // the lower levels), and a joint-space task stacks none.
      QVERIFY(last.rows <= kind.rows(s, t));
      QCOMPARE(last.rows > 0, kind.rows(s, t) > 0);
    }
    // An unknown word is refused with the table's words as the choices.
    json j = goodJson();
    j["tasks"][0]["type"] = "grasp";
    const std::string msg = errorOf([&] { parseSceneJson(j, "mem.json"); });
    for (const std::string_view w : words) QVERIFY2(msg.find(std::string(w)) != std::string::npos, msg.c_str());
  }

  // Issue 15: every preset offers at least one comparison its lesson can open with one
  // click, and each one builds a valid variant (the scene suite runs them all).
  void everyPresetOffersAComparison() {
    QVERIFY(fs::is_directory(DAL_SCENES_DIR));
    int presets = 0;
    for (const auto& e : fs::directory_iterator(DAL_SCENES_DIR)) {
      if (e.path().extension() != ".json") continue;
      const LoadResult r = loadScene(e.path().string());
      const Scene& s = r.scene;
      QVERIFY2(!s.comparisons.empty(), e.path().filename().c_str());
      QVERIFY2(r.warnings.empty(), r.warnings.empty() ? "" : r.warnings[0].c_str());
      for (const Comparison& c : s.comparisons) {
        QVERIFY2(!c.label.empty() && !c.set.empty() && comparisonProblem(s, c).empty(), e.path().filename().c_str());
        const Scene b = variantOf(s, c, s.name);
        Scene a = s;  // what the variant keeps of A: no comparisons, B's own expectations
        a.comparisons.clear();
        a.expectations = b.expectations;
        QVERIFY2(!(b == a), (e.path().filename().string() + ": " + c.label + " changes nothing").c_str());
      }
      ++presets;
    }
    QVERIFY(presets >= 27);
  }

  void writerKeepsWhatTheUserWrote() {
    const Scene s = loadScene(kGood).scene;
    const json w = json::parse(sceneToJson(s));
    QCOMPARE(w["schema"], json(kSceneSchema));
    QCOMPARE(w["arms"][0]["robot"], json("planar"));
    QCOMPARE(w["arms"][0]["base"]["theta"], json(0.1));  // the angle written, not atan2 of it
    QCOMPARE(w["arms"][1]["base"]["theta"], json(3.141592653589793));
    QVERIFY(w["arms"][0]["joints"][0].is_null());
    QCOMPARE(w["arms"][0]["joints"][1], json({{"lower", -1.7}, {"upper", 3.14}}));
    QCOMPARE(w["arms"][0]["joints"].size(), size_t(3));
    QVERIFY(!w["arms"][1].contains("joints"));  // no limits: nothing to write
    QCOMPARE(w["obstacles"][0]["center"], json({1.5, 2.1}));  // planar points stay 2-D
    // Schema order, not alphabetical.
    const std::string text = sceneToJson(s);
    QVERIFY(text.find("\"schema\"") < text.find("\"name\""));
    QVERIFY(text.find("\"arms\"") < text.find("\"tasks\""));
  }

  // A GUI that moves a base without touching base_rpy still gets a faithful file.
  void writerFallsBackToThePose() {
    Scene s = loadScene(kGood).scene;
    s.arms[1].base = planarPose(2.5, 0.5, -2.0);
    const Scene back = parseScene(sceneToJson(s), "written").scene;
    QVERIFY(back.arms[1].base.isApprox(s.arms[1].base, 1e-14));
    QVERIFY(std::abs(json::parse(sceneToJson(s))["arms"][1]["base"]["theta"].get<double>() + 2.0) < 1e-14);
  }

  void pathKinds_data() {
    QTest::addColumn<QString>("path");
    QTest::addColumn<int>("kind");
    QTest::newRow("hold") << R"({"kind": "hold", "to": [1.2, 1.4]})" << int(Path::Kind::Hold);
    QTest::newRow("circle")
        << R"({"kind": "circle", "center": [1.5, 1.5], "radius": 0.2, "period": 8,
               "phase": 1.5707963267948966, "normal": [0, 0, -1], "start_time": 1})"
        << int(Path::Kind::Circle);
    QTest::newRow("waypoints")
        << R"({"kind": "waypoints", "points": [[1, 1.5], [1.5, 1.5], [1.5, 2]], "times": [0, 2, 4.5]})"
        << int(Path::Kind::Waypoints);
  }
  void pathKinds() {
    QFETCH(QString, path);
    QFETCH(int, kind);
    json j = goodJson();
    applyOverride(j, "tasks[1].path", path.toStdString());
    const LoadResult r = parseSceneJson(j, "mem.json");
    QVERIFY(r.warnings.empty());
    const Path& p = r.scene.tasks[1].path;
    QCOMPARE(int(p.kind), kind);
    switch (p.kind) {
      case Path::Kind::Hold:
        QCOMPARE(p.to, Vec3(1.2, 1.4, 0));
        break;
      case Path::Kind::Circle:
        QCOMPARE(p.center, Vec3(1.5, 1.5, 0));
        QCOMPARE(p.radius, 0.2);
        QCOMPARE(p.period, 8.0);
        QCOMPARE(p.phase, M_PI / 2);
        QCOMPARE(p.normal, Vec3(0, 0, -1));
        QCOMPARE(p.start_time, 1.0);
        break;
      case Path::Kind::Waypoints:
        QCOMPARE(p.points.size(), size_t(3));
        QCOMPARE(p.points[2], Vec3(1.5, 2, 0));
        QCOMPARE(p.times, (std::vector<double>{0, 2, 4.5}));
        break;
      case Path::Kind::Line:
        QFAIL("not a row");
    }
    const Scene back = parseScene(sceneToJson(r.scene), "written").scene;
    QVERIFY2(back == r.scene, firstDifference(back, r.scene).c_str());
  }

  void robotFileArm() {
    const std::string text = R"({
      "schema": "dualarm-lab/scene/1", "name": "lwr_pair",
      "arms": [
        {"robot": "lwr4plus_planar", "base": {"x": 0, "y": 0, "theta": 0},
         "q0": [0.1, 0.2, 0.3], "joints": [null, {"upper": 1.0, "velocity": 0.5}]},
        {"robot": "lwr4plus_planar", "base": {"x": 1.2, "y": 0, "theta": 3.141592653589793},
         "q0": [-0.1, -0.2, -0.3]}],
      "tasks": [{"type": "relative"}],
      "sim": {"dt": 0.01, "duration": 1}})";
    const LoadResult r = parseScene(text, "mem.json");
    const ArmSpec& A = r.scene.arms[0];
    const RobotModel file = loadRobotModel("lwr4plus_planar");
    QCOMPARE(A.model.dof(), 3);
    QCOMPARE(r.scene.arms[1].name, std::string("B"));  // default names A, B
    QCOMPARE(A.model.joints[0], file.joints[0]);
    QCOMPARE(A.model.joints[1].lower, file.joints[1].lower);
    QCOMPARE(A.model.joints[1].upper, 1.0);
    QCOMPARE(A.model.joints[1].velocity, 0.5);
    QCOMPARE(A.joint_overrides.size(), size_t(2));
    QVERIFY(A.joint_overrides[0].empty());
    QCOMPARE(A.model.link_width, file.link_width);
    QVERIFY(A.model.hardware.has_value());

    // Saved as the id plus the overrides, not as an inlined model.
    const std::string out = sceneToJson(r.scene);
    const json w = json::parse(out);
    QCOMPARE(w["arms"][0]["robot"], json("lwr4plus_planar"));
    QCOMPARE(w["arms"][0]["joints"], json::parse(R"([null, {"upper": 1.0, "velocity": 0.5}])"));
    QVERIFY(!w["arms"][0].contains("links"));
    QVERIFY(out.find("hardware") == std::string::npos && out.find("\"dh\"") == std::string::npos);
    QVERIFY(parseScene(out, "written").scene == r.scene);

    // Beyond the robot's joints, or overriding into lower > upper.
    json j = json::parse(text);
    j["arms"][0]["joints"] = json::parse("[null, null, null, null]");
    QVERIFY(errorOf([&] { parseSceneJson(j, "mem.json"); })
                .find("mem.json: arms[0].joints has 4 entries, the robot has 3 joints") == 0);
    j["arms"][0]["joints"] = json::parse(R"([{"upper": -3}])");
    const std::string e = errorOf([&] { parseSceneJson(j, "mem.json"); });
    QVERIFY2(e.find("mem.json: arms[0].joints[0]: lower ") == 0, e.c_str());
  }

  void spatialScene() {
    const std::string text = R"({
      "schema": "dualarm-lab/scene/1", "name": "lwr_spatial",
      "arms": [
        {"name": "L", "robot": "lwr4plus", "base": {"xyz": [0, 0.4, 0], "rpy": [0.3, -0.2, 1.0]},
         "q0": [0, 0.5, 0, -1.0, 0, 0.5, 0], "orientation": "specified"},
        {"name": "R", "robot": "lwr4plus", "base": {"xyz": [0, -0.4, 0]},
         "q0": [0, 0.5, 0, -1.0, 0, 0.5, 0]}],
      "obstacles": [{"shape": "circle", "center": [0.5, 0, 0.6], "radius": 0.05}],
      "tasks": [{"type": "relative"},
                {"type": "absolute", "path": {"kind": "circle", "center": [0.5, 0, 0.5],
                 "radius": 0.1, "period": 4, "normal": [1, 0, 0]}}],
      "sim": {"dt": 0.01, "duration": 4}})";
    const Scene s = parseScene(text, "mem.json").scene;
    QCOMPARE(s.space(), Space::Spatial);
    QCOMPARE(s.dof(), 14);
    // R = Rz(yaw) Ry(pitch) Rx(roll), built here from elementary rotations.
    const Mat3 Rx = Eigen::AngleAxisd(0.3, Vec3::UnitX()).toRotationMatrix();
    const Mat3 Ry = Eigen::AngleAxisd(-0.2, Vec3::UnitY()).toRotationMatrix();
    const Mat3 Rz = Eigen::AngleAxisd(1.0, Vec3::UnitZ()).toRotationMatrix();
    QVERIFY(s.arms[0].base.linear().isApprox(Rz * Ry * Rx, 1e-15));
    QCOMPARE(Vec3(s.arms[0].base.translation()), Vec3(0, 0.4, 0));
    QCOMPARE(s.obstacles[0].center, Vec3(0.5, 0, 0.6));
    QCOMPARE(s.tasks[1].path.normal, Vec3(1, 0, 0));
    const Scene back = parseScene(sceneToJson(s), "written").scene;
    QVERIFY2(back == s, firstDifference(back, s).c_str());

    // A moved base without angles: the writer extracts roll, pitch, yaw from the matrix.
    Scene edited = s;
    edited.arms[1].base.linear() = (Rz * Ry * Rx).transpose();
    const Scene back2 = parseScene(sceneToJson(edited), "written").scene;
    QVERIFY(back2.arms[1].base.isApprox(edited.arms[1].base, 1e-14));

    // Points must be 3-D, and a planar base form is not a spatial one.
    json j = json::parse(text);
    j["obstacles"][0]["center"] = json::parse("[0.5, 0]");
    QVERIFY(errorOf([&] { parseSceneJson(j, "m"); })
                .find("m: obstacles[0].center must be [x, y, z] in a spatial scene") == 0);
    j = json::parse(text);
    j["arms"][0]["base"] = json::parse(R"({"x": 1})");
    const LoadResult r = parseSceneJson(j, "m");
    QVERIFY(r.warnings.size() == 1 && r.warnings[0].find("arms[0].base.x: not used") != std::string::npos);
    j = json::parse(text);
    j["arms"][1]["robot"] = "lwr4plus_planar";
    j["arms"][1]["q0"] = json::parse("[0, 0, 0]");
    QVERIFY(errorOf([&] { parseSceneJson(j, "m"); })
                .find("m: arms[1].robot: planar and spatial arms cannot share a scene") == 0);
  }

  void overrides_data() {
    QTest::addColumn<QString>("path");
    QTest::addColumn<QString>("value");
    QTest::newRow("damping") << "controller.damping" << "0.07";
    QTest::newRow("task gain") << "tasks[2].gain" << "3";
    QTest::newRow("link length") << "arms[1].links[2].length" << "0.5";
    QTest::newRow("fault time") << "faults[0].time" << "6";
    QTest::newRow("plain string") << "controller.solver" << "dls";
    QTest::newRow("json string") << "controller.hierarchy" << "\"successive\"";
    QTest::newRow("bool") << "controller.supervisor" << "false";
    QTest::newRow("array") << "tasks[0].target" << "[0.1, 0.2, 0.3]";
    QTest::newRow("array element") << "arms[0].q0[1]" << "0.25";
    QTest::newRow("object") << "object" << R"({"shape": "circle", "radius": 0.2})";
    QTest::newRow("joint limit") << "arms[0].joints[1].lower" << "-1.5";
    QTest::newRow("new joint entry") << "arms[1].joints" << R"([{"velocity": 2}])";
    QTest::newRow("path point") << "tasks[1].path.to" << "[2.5, 1.5]";
    QTest::newRow("critical h") << "tasks[3].joints[0].h" << "35";
    QTest::newRow("expectation") << "expectations.max_relative_position_error.max" << "0.001";
    QTest::newRow("new expectation") << "expectations.max_joint_speed.max" << "2";
    QTest::newRow("sim") << "sim.duration" << "3";
    QTest::newRow("pseudo-inverse") << "controller.pseudo_inverse" << "moore_penrose";
    QTest::newRow("filter threshold") << "controller.filter_threshold" << "0.1";
    QTest::newRow("filter damping") << "controller.filter_damping" << "0.2";
    QTest::newRow("time law") << "controller.time_law" << "scaled";
  }
  void overrides() {
    QFETCH(QString, path);
    QFETCH(QString, value);
    json j = goodJson();
    applyOverride(j, path.toStdString(), value.toStdString());
    const LoadResult r = parseSceneJson(j, "mem.json");
    QVERIFY(r.warnings.empty());
    QVERIFY(!(r.scene == loadScene(kGood).scene));  // it changed something
    // The Scene carries the value: writing it back gives it at the same path.
    json expected = json::parse(value.toStdString(), nullptr, false);
    if (expected.is_discarded()) expected = value.toStdString();
    const json written = at(json::parse(sceneToJson(r.scene)), path.toStdString());
    // nlohmann compares 6 and 6.0 as equal numbers; the writer prints doubles.
    QVERIFY2(written == expected, (written.dump() + " != " + expected.dump()).c_str());
  }
  void overridesReachTheScene() {
    json j = goodJson();
    applyOverride(j, "controller.damping", "0.07");
    applyOverride(j, "tasks[2].gain", "3");
    applyOverride(j, "arms[1].links[2].length", "0.5");
    applyOverride(j, "faults[0].time", "6");
    applyOverride(j, "controller.solver", "dls");
    const Scene s = parseSceneJson(j, "mem.json").scene;
    QCOMPARE(s.controller.damping, 0.07);
    QCOMPARE(s.tasks[2].gain, 3.0);
    QCOMPARE(s.arms[1].model.dh[2].a, 0.5);
    QCOMPARE(s.faults[0].time, 6.0);
    QCOMPARE(s.controller.solver, Solver::DLS);
    // A missing object on the way is created.
    json k = goodJson();
    k.erase("controller");
    applyOverride(k, "controller.rank_tolerance", "1e-9");
    QCOMPARE(parseSceneJson(k, "mem.json").scene.controller.rank_tolerance, 1e-9);
    // An override can make the scene invalid; the parse then names the path.
    applyOverride(k, "controller.damping", "-1");
    QVERIFY(errorOf([&] { parseSceneJson(k, "mem.json"); })
                .find("mem.json: controller.damping must be >= 0") == 0);
  }

  // The two readings of issue 22 are read by name, default to today's behaviour, and a
  // wrong value names the field and the choices.
  void readingsAreNamed() {
    json j = goodJson();
    const ControllerSpec d = parseSceneJson(j, "mem.json").scene.controller;
    QCOMPARE(d.pseudo_inverse, PseudoInverse::Filtered);
    QCOMPARE(d.filter_threshold, 0.04);
    QCOMPARE(d.filter_damping, 0.05);
    QCOMPARE(d.time_law, TimeLaw::Clock);
    const json w = json::parse(sceneToJson(parseSceneJson(j, "mem.json").scene))["controller"];
    QCOMPARE(w["pseudo_inverse"].get<std::string>(), std::string("filtered"));
    QCOMPARE(w["time_law"].get<std::string>(), std::string("clock"));
    const std::pair<const char*, const char*> bad[] = {
        {"controller.pseudo_inverse=magic", "controller.pseudo_inverse: \"magic\" is not one of filtered, moore_penrose"},
        {"controller.time_law=later", "controller.time_law: \"later\" is not one of clock, scaled"},
        {"controller.filter_threshold=-0.01", "controller.filter_threshold must be >= 0, got -0.01"},
        {"controller.filter_damping=0", "controller.filter_damping must be > 0, got 0"},
        {"controller.filter_damping=\"big\"", "controller.filter_damping must be a number, got string"}};
    for (const auto& [set, message] : bad) {
      json k = goodJson();
      const std::string a = set, path = a.substr(0, a.find('=')), value = a.substr(a.find('=') + 1);
      const std::string e = errorOf([&] {
        applyOverride(k, path, value);
        parseSceneJson(k, "mem.json");
      });
      QVERIFY2(e.find(message) != std::string::npos, (a + ": " + e).c_str());
    }
  }

  void badOverride_data() {
    QTest::addColumn<QString>("path");
    QTest::addColumn<QString>("value");
    QTest::addColumn<QString>("expected");
    QTest::newRow("unknown key") << "controller.dampng" << "0.1"
                                 << "--set controller.dampng: controller.dampng: unknown key";
    QTest::newRow("unknown top") << "colour" << "red" << "colour: unknown key";
    QTest::newRow("unknown nested") << "sim.integrator.order" << "2" << "sim.integrator: unknown key";
    QTest::newRow("other task's key") << "tasks[0].threshold" << "0.1"
                                      << "tasks[0].threshold: not used by a relative task";
    QTest::newRow("index past end") << "tasks[9].gain" << "1"
                                    << "tasks[9] does not exist (tasks has 6 entries)";
    QTest::newRow("no such array") << "faultz[0].time" << "1" << "faultz does not exist";
    QTest::newRow("through a number") << "arms[0].links[0].length.x" << "1"
                                      << "arms[0].links[0].length is number, not an object";
    QTest::newRow("index a string") << "name[0]" << "x" << "name is string, not an array";
    QTest::newRow("bad index") << "tasks[x].gain" << "1" << "malformed path (index must be a number";
    QTest::newRow("empty") << "" << "1" << "malformed path (empty";
    QTest::newRow("double dot") << "controller..damping" << "1" << "malformed path (empty key";
    QTest::newRow("leading index") << "[0].gain" << "1" << "malformed path (must start with a key";
    QTest::newRow("unclosed") << "tasks[1.gain" << "1" << "malformed path (unclosed or empty [ ]";
    QTest::newRow("bad value key")
        << "object" << R"({"shape": "circle", "radius": 0.1, "radus": 0.1})" << "object.radus: unknown key";
  }
  void badOverride() {
    QFETCH(QString, path);
    QFETCH(QString, value);
    QFETCH(QString, expected);
    json j = goodJson();
    const json before = j;
    const std::string msg = errorOf([&] { applyOverride(j, path.toStdString(), value.toStdString()); });
    QVERIFY2(msg.rfind("--set " + path.toStdString(), 0) == 0, msg.c_str());
    QVERIFY2(msg.find(expected.toStdString()) != std::string::npos, msg.c_str());
    QCOMPARE(j, before);  // a refused override leaves the document as it was
  }

  // validate() serves edited scenes too (the GUI calls it without any file).
  void validateEditedScene() {
    Scene s = loadScene(kGood).scene;
    validate(s);
    s.arms[0].q0[1] = 3.2;
    QCOMPARE(QString::fromStdString(errorOf([&] { validate(s); })),
             QString("arms[0].q0[1] = 3.2 is outside [-1.7, 3.14]"));
    s = loadScene(kGood).scene;
    s.arms[1].model.dh[2].a = 0;
    QCOMPARE(QString::fromStdString(errorOf([&] { validate(s); })),
             QString("arms[1].links[2].length must be > 0, got 0"));
    s = loadScene(kGood).scene;
    s.expectations[0].metric = "a.b";
    QVERIFY(errorOf([&] { validate(s); }).find("letters, digits and _ only") != std::string::npos);
    s = loadScene(kGood).scene;
    s.expectations.push_back(s.expectations[0]);  // a file cannot hold a metric twice
    QVERIFY(errorOf([&] { validate(s); }).find("listed twice") != std::string::npos);
    s = loadScene(kGood).scene;
    s.arms[0].joint_overrides.resize(1);
    QVERIFY(errorOf([&] { validate(s); }).find("arms[0].joints: a planar arm keeps") == 0);
  }

  void writerRefusesInvalidUtf8() {
    Scene s = loadScene(kGood).scene;
    s.title = "caf\xe9";  // Latin-1, not UTF-8
    QVERIFY(errorOf([&] { sceneToJson(s); }).rfind("scene writer: ", 0) == 0);
  }

  void saveRefusesInvalidAndKeepsOldFile() {
    QTemporaryDir dir;
    const std::string out = dir.path().toStdString() + "/s.json";
    Scene s = loadScene(kGood).scene;
    saveScene(s, out);
    const std::string before = slurp(out);
    s.dt = -1;
    const std::string msg = errorOf([&] { saveScene(s, out); });
    QVERIFY2(msg.find(out + ": not saved: sim.dt must be > 0") == 0, msg.c_str());
    QCOMPARE(slurp(out), before);
  }

  void hugeFileRefused() {
    QTemporaryDir dir;
    const std::string big = dir.path().toStdString() + "/big.json";
    const int fd = ::open(big.c_str(), O_CREAT | O_WRONLY, 0644);
    QVERIFY(fd >= 0);
    QCOMPARE(::ftruncate(fd, 100 << 20), 0);  // sparse: no 100 MB written to disk
    ::close(fd);
    const std::string msg = errorOf([&] { loadScene(big); });
    QVERIFY2(msg.find(big + ": file is 104857600 bytes, more than the 4194304 accepted") == 0,
             msg.c_str());
  }

  void directoryRefused() {
    QTemporaryDir dir;
    const std::string msg = errorOf([&] { loadScene(dir.path().toStdString()); });
    QCOMPARE(QString::fromStdString(msg), dir.path() + ": is a directory, not a file");
  }

  void missingFile() {
    const std::string msg = errorOf([&] { loadScene(kData + "/no_such_scene.json"); });
    QVERIFY2(msg.find(kData + "/no_such_scene.json: cannot open: No such file") == 0, msg.c_str());
  }

  void unreadableFile() {
    if (::geteuid() == 0) QSKIP("running as root: permissions do not stop root from reading");
    QTemporaryDir dir;
    const std::string path = dir.path().toStdString() + "/locked.json";
    std::ofstream(path) << slurp(kGood);
    QCOMPARE(::chmod(path.c_str(), 0), 0);
    const std::string msg = errorOf([&] { loadScene(path); });
    ::chmod(path.c_str(), 0644);
    QVERIFY2(msg.find(path + ": cannot read") == 0, msg.c_str());
  }

  // Every value of the good scene replaced by values of every JSON type and by extreme
  // numbers: the parser either accepts (and the result is valid and round-trips) or
  // throws dal::Error with the source prefix; nothing else escapes.
  void everyValueMutated() {
    const json good = goodJson();
    std::vector<json::json_pointer> nodes;
    const std::function<void(const json&, const json::json_pointer&)> walk =
        [&](const json& v, const json::json_pointer& p) {
          if (!p.empty()) nodes.push_back(p);
          if (v.is_object())
            for (auto it = v.begin(); it != v.end(); ++it) walk(*it, p / it.key());
          if (v.is_array())
            for (size_t i = 0; i < v.size(); ++i) walk(v[i], p / i);
        };
    walk(good, json::json_pointer());
    const std::vector<json> replacements = {
        nullptr, "x", true, -1, 0, 1, 2147483648LL, 1e300, -1e300, 1e-300,
        json::array(), json::object(), json::array({1, 2}), json::parse(R"({"x": 1})")};
    int accepted = 0, refused = 0;
    for (const auto& p : nodes) {
      for (const json& r : replacements) {
        json j = good;
        j[p] = r;
        const std::string what = p.to_string() + " = " + r.dump();
        try {
          const Scene s = parseSceneJson(j, "mem.json").scene;
          validate(s);
          const Scene back = parseScene(sceneToJson(s), "written").scene;
          QVERIFY2(back == s, (what + ": round trip differs in " + firstDifference(back, s)).c_str());
          ++accepted;
        } catch (const Error& e) {
          QVERIFY2(std::string(e.what()).rfind("mem.json: ", 0) == 0, (what + ": " + e.what()).c_str());
          ++refused;
        } catch (const std::exception& e) {
          QFAIL((what + ": escaped as " + typeid(e).name() + ": " + e.what()).c_str());
        }
      }
    }
    QVERIFY(nodes.size() > 150);
    QVERIFY(accepted > 0 && refused > 0);
    qInfo("%zu nodes x %zu values: %d accepted, %d refused", nodes.size(), replacements.size(),
          accepted, refused);
  }

  // Deep nesting must end in an error, not a stack overflow.
  void deeplyNestedJson() {
    const int depth = 200000;
    const std::string text = std::string(depth, '[') + std::string(depth, ']');
    // Refused before parsing (issue 13: 200 000 levels overflowed the stack in the headless
    // mode's copy of the document), naming where level 201 opens.
    QCOMPARE(QString::fromStdString(errorOf([&] { parseScene(text, "deep.json"); })).section(" (", 0, 0),
             QString("deep.json: line 1, column 201: nested deeper than 200 levels"));
    const std::string in_arms = R"({"name": "x", "arms": )" + text + "}";
    QVERIFY(errorOf([&] { parseScene(in_arms, "deep.json"); }).find("deep.json: line 1, column 222: nested") == 0);
  }
};

QTEST_APPLESS_MAIN(TestSceneIo)
#include "test_scene_io.moc"
