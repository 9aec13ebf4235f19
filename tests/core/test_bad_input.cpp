// Bad-input catalogue: scene files, robot files and trajectory files that must be refused,
// each with a dal::Error whose message names the file, the place in it (JSON path, line,
// document/point) and the problem. The fixtures are written at test time into a
// QTemporaryDir (nothing is committed but this table). Each message is printed with
// qInfo, so `core_test_bad_input -v1` (or the CTest log) lists the whole catalogue.
//
// Outside the file catalogue: a grasp the arms cannot reach parses, and the Simulation
// refuses it (reachability()).
#include <QtTest>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>

#include "core/io/atomic_file.h"
#include "core/io/nesting.h"
#include "core/io/robot_io.h"
#include "core/io/scene_io.h"
#include "core/io/trajectory_io.h"
#include "core/sim/simulation.h"

using namespace dal;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kData = DAL_TEST_DATA_DIR;

enum Kind { kScene = 0, kRobot = 1, kTraj = 2 };

json sceneGood() { return json::parse(readFile(kData + "/scene_good.json")); }
json robotGood() { return json::parse(readFile(std::string(DAL_ROBOTS_DIR) + "/lwr4plus_planar.json")); }

// j with the value at JSON pointer `ptr` replaced (or erased when v is discarded).
json with(json j, const std::string& ptr, const json& v) {
  j[json::json_pointer(ptr)] = v;
  return j;
}
json without(json j, const std::string& ptr) {
  const json::json_pointer p(ptr);
  j[p.parent_pointer()].erase(p.back());
  return j;
}
QByteArray bytes(const json& j) { return QByteArray::fromStdString(j.dump(2)); }
// Text of j with the first occurrence of `from` replaced by `to` (for non-JSON literals).
QByteArray replaced(const json& j, const std::string& from, const std::string& to) {
  std::string s = j.dump(2);
  const size_t k = s.find(from);
  if (k == std::string::npos) return "MISSING " + QByteArray::fromStdString(from);
  s.replace(k, from.size(), to);
  return QByteArray::fromStdString(s);
}

const char* const kBaxterHeader =
    "time,left_s0,left_s1,left_e0,left_e1,left_w0,left_w1,left_w2,left_gripper,"
    "right_s0,right_s1,right_e0,right_e1,right_w0,right_w1,right_w2,right_gripper\n";
QByteArray baxterRow(const char* t, const char* v = "0.1") {
  QByteArray r = t;
  for (int i = 0; i < 16; ++i) r += QByteArray(",") + (i == 7 || i == 15 ? "100" : v);
  return r + "\n";
}
QByteArray krlLine(const char* e1, const char* t, bool a6 = true) {
  QByteArray s = "  PTP {E6AXIS: A1 0.0, A2 10.0, A3 0.0, A4 -20.0, A5 0.0";
  if (a6) s += ", A6 5.0";
  return s + ", E1 " + e1 + "} ; t " + t + "\n";
}
const char* const kYamlHead =
    "header:\n  seq: 0\n  stamp: {secs: 0, nsecs: 0}\n  frame_id: ''\n"
    "joint_names: [q1, q2, q3]\npoints:\n";

std::string errorOf(int kind, const std::string& path) {
  try {
    if (kind == kScene) loadScene(path);
    else if (kind == kRobot) loadRobotModel(path);
    else loadTrajectory(path);
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("NOT dal::Error (") + typeid(e).name() + "): " + e.what();
  }
  return "";
}

}  // namespace

class TestBadInput : public QObject {
  Q_OBJECT
 private slots:
  void catalogue_data();
  void catalogue();
  void unknownRobotId();
  void reachability();
  void refusedLiveEditChangesNothing();
  void nestingBoundEveryReader();
};

// Columns: which loader, the file name, its content (or a special: "@big" 100 MB sparse,
// "@dir" a directory, "@noperm" mode 000), the place the message must name ("" = the file
// itself is the place) and the problem it must name (substrings).
void TestBadInput::catalogue_data() {
  QTest::addColumn<int>("kind");
  QTest::addColumn<QString>("file");
  QTest::addColumn<QByteArray>("content");
  QTest::addColumn<QString>("place");
  QTest::addColumn<QString>("problem");

  const json s = sceneGood();
  const std::string good = s.dump(2);
  auto S = [&](const char* tag, const QByteArray& c, const char* place, const char* problem) {
    QTest::newRow(tag) << int(kScene) << QString(tag) + ".json" << c << place << problem;
  };
  // ---- scene files
  S("scene_not_json", "this is a scene, honest", "line 1", "not valid JSON");
  S("scene_truncated", QByteArray::fromStdString(good.substr(0, good.size() / 2)), "line", "not valid JSON");
  S("scene_empty", "", "line 1", "not valid JSON");
  S("scene_wrong_type_q0", bytes(with(s, "/arms/0/q0", "straight")), "arms[0].q0", "array");
  S("scene_wrong_type_dt", bytes(with(s, "/sim/dt", "fast")), "sim.dt", "number");
  S("scene_wrong_type_top", "[1, 2, 3]", "", "object");
  S("scene_missing_links", bytes(without(s, "/arms/0/links")), "arms[0]", "links");
  S("scene_missing_q0", bytes(without(s, "/arms/1/q0")), "arms[1]", "q0");
  S("scene_missing_path_to", bytes(without(s, "/tasks/1/path/to")), "tasks[1].path", "to");
  S("scene_nan_literal", replaced(s, "0.002", "NaN"), "line", "NaN");
  S("scene_infinity_literal", replaced(s, "0.002", "Infinity"), "line", "NaN and Infinity");
  S("scene_number_overflow", replaced(s, "0.002", "1e999"), "", "1e999");
  S("scene_link_zero", bytes(with(s, "/arms/0/links/0/length", 0.0)), "arms[0].links[0].length", "> 0");
  S("scene_link_negative", bytes(with(s, "/arms/1/links/2/length", -1.0)), "arms[1].links[2].length", "> 0");
  S("scene_width_negative", bytes(with(s, "/arms/0/links/1/width", -0.05)), "arms[0].links[1].width", "");
  S("scene_object_radius_zero", bytes(with(with(s, "/object", json{{"shape", "circle"}}), "/object/radius", 0.0)),
    "object.radius", "> 0");
  S("scene_obstacle_radius_negative", bytes(with(s, "/obstacles/0/radius", -0.1)), "obstacles[0].radius", "> 0");
  S("scene_dt_negative", bytes(with(s, "/sim/dt", -0.001)), "sim.dt", "> 0");
  S("scene_lower_gt_upper",
    bytes(with(s, "/arms/0/joints/1", json{{"lower", 2.0}, {"upper", 1.0}})), "arms[0]", "lower 2 > upper 1");
  S("scene_q0_outside_limits", bytes(with(s, "/arms/0/q0/1", 3.5)), "arms[0].q0[1]", "outside");
  S("scene_unknown_robot",
    bytes(with(without(s, "/arms/0/links"), "/arms/0/robot", "no_such_robot")), "arms[0].robot", "no_such_robot");
  {
    json j = s;
    j["arms"][0]["links"] = json::array();
    j["arms"][0]["q0"] = json::array();
    for (int i = 0; i < 13; ++i) {
      j["arms"][0]["links"].push_back({{"length", 0.1}});
      j["arms"][0]["q0"].push_back(0.0);
    }
    j["arms"][0].erase("joints");
    S("scene_too_many_joints", bytes(j), "arms[0].links", "at most");
    json o = s;
    for (int i = 0; i < 70; ++i)
      o["obstacles"].push_back({{"shape", "circle"}, {"center", {5.0 + i, 5.0}}, {"radius", 0.01}});
    S("scene_too_many_obstacles", bytes(o), "obstacles", "at most 64");
    json a = s;
    a["arms"].push_back(a["arms"][1]);
    a["arms"][2]["name"] = "C";
    S("scene_three_arms", bytes(a), "arms", "one or two arms");
  }
  S("scene_decreasing_waypoint_times",
    bytes(with(s, "/tasks/1/path", json{{"kind", "waypoints"}, {"points", {{1.0, 1.5}, {1.5, 1.5}, {2.0, 1.5}}},
                                        {"times", {0.0, 2.0, 1.0}}})),
    "tasks[1].path.times[2]", "");
  S("scene_fault_joint_out_of_range", bytes(with(s, "/faults/0/joint", 7)), "faults[0].joint", "out of range");
  S("scene_big", "@big", "", "bytes");
  S("scene_directory", "@dir", "", "is a directory");
  S("scene_no_permission", "@noperm", "", "cannot read");
  // Deep nesting (issue 13): 200 000 '[' segfaulted the headless mode (a copy of the
  // document recursed); every reader now refuses more than kMaxNestingDepth levels.
  const QByteArray deep = QByteArray(200000, '[') + QByteArray(200000, ']');
  S("scene_nested_200k", deep, "line 1, column 201", "nested deeper than 200 levels");
  S("scene_nested_objects", QByteArray("{\"a\":").repeated(150000) + "1" + QByteArray(150000, '}'),
    "line 1, column 1001", "nested deeper than 200 levels");

  // ---- robot files
  const json r = robotGood();
  const std::string rgood = r.dump(2);
  auto R = [&](const char* tag, const QByteArray& c, const char* place, const char* problem) {
    QTest::newRow(tag) << int(kRobot) << QString(tag) + ".json" << c << place << problem;
  };
  R("robot_not_json", "DH? what DH?", "line 1, column 1", "not valid JSON");
  R("robot_truncated", QByteArray::fromStdString(rgood.substr(0, rgood.size() / 3)), "line", "not valid JSON");
  R("robot_wrong_type_lower", bytes(with(r, "/joints/0/lower", "low")), "joints[0].lower", "must be a number");
  R("robot_wrong_type_joints", bytes(with(r, "/joints", 3)), "joints", "array");
  R("robot_missing_dh", bytes(without(r, "/joints/1/dh")), "joints[1]", "dh");
  R("robot_missing_name", bytes(without(r, "/joints/2/name")), "joints[2]", "name");
  R("robot_nan_literal", replaced(r, "\"a\": 0.39", "\"a\": NaN"), "line", "not valid JSON");
  R("robot_number_overflow", replaced(r, "\"a\": 0.39", "\"a\": 1e999"), "", "1e999");
  R("robot_velocity_zero", bytes(with(r, "/joints/0/velocity", 0.0)), "joints[0].velocity", "> 0");
  R("robot_velocity_negative", bytes(with(r, "/joints/1/velocity", -1.0)), "joints[1].velocity", "> 0");
  R("robot_link_width_negative", bytes(with(r, "/links/0/width", -0.12)), "links[0].width", "");
  R("robot_lower_gt_upper", bytes(with(with(r, "/joints/1/lower", 1.0), "/joints/1/upper", -1.0)), "joints[1]",
    "lower");
  {
    json j = r;
    j.erase("hardware");
    j.erase("links");
    for (int i = 0; i < 10; ++i) j["joints"].push_back(j["joints"][0]);
    for (int i = 0; i < 13; ++i) j["joints"][i]["name"] = "j" + std::to_string(i);
    R("robot_too_many_joints", bytes(j), "joints", "12");
  }
  R("robot_big", "@big", "", "bytes");
  R("robot_directory", "@dir", "", "is a directory");
  R("robot_no_permission", "@noperm", "", "cannot read");
  R("robot_nested_200k", deep, "line 1, column 201", "nested deeper than 200 levels");

  // ---- trajectory files
  auto T = [&](const char* tag, const char* ext, const QByteArray& c, const char* place, const char* problem) {
    QTest::newRow(tag) << int(kTraj) << QString(tag) + ext << c << place << problem;
  };
  T("traj_not_csv", ".csv", "\x7f" "ELF binary garbage\n\x01\x02", ":1", "wrong header");
  T("traj_empty_csv", ".csv", "", ":1", "empty file");
  T("traj_baxter_truncated_row", ".csv", QByteArray(kBaxterHeader) + baxterRow("0") + "0.1,0.1,0.2", ":3",
    "columns, expected 17");
  T("traj_baxter_wrong_type", ".csv", QByteArray(kBaxterHeader) + baxterRow("0", "abc"), ":2", "not a number");
  T("traj_baxter_infinity", ".csv", QByteArray(kBaxterHeader) + baxterRow("0", "inf"), ":2", "finite");
  T("traj_baxter_gripper_range", ".csv",
    QByteArray(kBaxterHeader) + "0" + QByteArray(",0.1").repeated(7) + ",150" + QByteArray(",0.1").repeated(7) +
        ",100\n",
    ":2", "outside 0..100");
  T("traj_baxter_decreasing_time", ".csv",
    QByteArray(kBaxterHeader) + baxterRow("0") + baxterRow("0.2") + baxterRow("0.1"), ":4", "not after");
  T("traj_csv_nan", ".csv", "time,q1,q2\n0,0.1,0.2\n0.1,nan,0.2\n", ":3", "finite");
  T("traj_csv_wrong_joint_count", ".csv", "time,q1,q2,q3\n0,0.1,0.2,0.3\n0.1,0.1,0.2\n", ":3",
    "3 columns, expected 4");
  T("traj_csv_decreasing_time", ".csv", "time,q1\n0,0\n0.5,0.1\n0.4,0.2\n", ":4", "not after");
  T("traj_csv_equal_time", ".csv", "time,q1\n0,0\n0.5,0.1\n0.5,0.2\n", ":4", "not after");
  T("traj_csv_no_rows", ".csv", "time,q1,q2\n", "", "no rows");
  T("traj_yaml_not_yaml", ".yaml", "joint_names: [q1, q2\npoints: {", ":", "invalid YAML");
  T("traj_yaml_missing_time", ".yaml",
    QByteArray(kYamlHead) + "  - positions: [0.1, 0.2, 0.3]\n", "point 0", "time_from_start");
  T("traj_yaml_wrong_joint_count", ".yaml",
    QByteArray(kYamlHead) + "  - positions: [0.1, 0.2]\n    time_from_start: {secs: 0, nsecs: 0}\n", "point 0",
    "2 values for 3");
  T("traj_yaml_wrong_type", ".yaml",
    QByteArray(kYamlHead) + "  - positions: [0.1, zero, 0.3]\n    time_from_start: {secs: 0, nsecs: 0}\n",
    "positions[1]", "");
  T("traj_yaml_decreasing_time", ".yaml",
    QByteArray(kYamlHead) + "  - positions: [0.1, 0.2, 0.3]\n    time_from_start: {secs: 1, nsecs: 0}\n" +
        "  - positions: [0.1, 0.2, 0.3]\n    time_from_start: {secs: 0, nsecs: 500000000}\n",
    "point 1", "not after");
  T("traj_krl_missing_axis", ".src", QByteArray("DEF replay( )\n") + krlLine("0", "0", false) + "END\n", ":2",
    "A6 is missing");
  T("traj_krl_truncated", ".src", QByteArray("DEF replay( )\n") + krlLine("0", "0") + krlLine("1", "0.1"), ":3",
    "missing END");
  T("traj_krl_nan", ".src", QByteArray("DEF replay( )\n") + krlLine("nan", "0") + "END\n", ":2", "finite");
  T("traj_krl_decreasing_time", ".src",
    QByteArray("DEF replay( )\n") + krlLine("0", "1") + krlLine("1", "0.5") + "END\n", ":3", "not after");
  T("traj_unknown_extension", ".txt", "time,q1\n0,0\n", "", "cannot tell the format");
  T("traj_big", ".csv", "@big", "", "bytes");
  T("traj_directory", ".csv", "@dir", "", "is a directory");
  T("traj_no_permission", ".yaml", "@noperm", "", "cannot read");
  T("traj_yaml_nested_flow", ".yaml", QByteArray(kYamlHead) + "  - positions: " + deep + "\n", "line 7",
    "nested deeper than 200 levels");
  T("traj_yaml_nested_block", ".yaml", QByteArray(kYamlHead) + "  - " + QByteArray("- ").repeated(200000) + "x\n",
    "line 7", "nested deeper than 200 levels");
  T("traj_csv_brackets", ".csv", "time,q1\n0," + deep + "\n", ":2", "is not a finite number: '[[[[");
}

void TestBadInput::catalogue() {
  QFETCH(int, kind);
  QFETCH(QString, file);
  QFETCH(QByteArray, content);
  QFETCH(QString, place);
  QFETCH(QString, problem);
  QTemporaryDir dir;
  QVERIFY(dir.isValid());
  const std::string path = dir.filePath(file).toStdString();
  if (content == "@dir") {
    QVERIFY(fs::create_directory(path));
  } else if (content == "@big") {
    {
      std::ofstream(path, std::ios::binary) << "{";
    }
    fs::resize_file(path, 100u << 20);  // sparse: no 100 MB written
  } else {
    std::ofstream(path, std::ios::binary).write(content.constData(), content.size());
    if (content == "@noperm") {
      if (::geteuid() == 0) QSKIP("running as root: permissions are not enforced");
      fs::permissions(path, fs::perms::none);
    }
  }
  const std::string msg = errorOf(kind, path);
  qInfo("%s -> %s", qPrintable(file), msg.c_str());
  QVERIFY2(!msg.empty(), "accepted");
  QVERIFY2(msg.rfind("NOT dal::Error", 0) != 0, msg.c_str());
  QVERIFY2(msg.find(path) != std::string::npos, ("does not name the file: " + msg).c_str());
  QVERIFY2(msg.find(place.toStdString()) != std::string::npos, ("does not name the place: " + msg).c_str());
  QVERIFY2(msg.find(problem.toStdString()) != std::string::npos, ("does not name the problem: " + msg).c_str());
  // The place must come after the file name (it is "<file>: <place>: <problem>").
  QVERIFY(msg.find(place.toStdString(), msg.find(path) + path.size()) != std::string::npos);
}

// An unknown robot id is not a file: the message names the id and lists the known ones.
void TestBadInput::unknownRobotId() {
  const std::string msg = [] {
    try {
      loadRobotModel("no_such_robot");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  qInfo("loadRobotModel(\"no_such_robot\") -> %s", msg.c_str());
  QVERIFY(msg.find("no_such_robot") != std::string::npos);
  QVERIFY(msg.find("lwr4plus") != std::string::npos);  // the known ids are listed
}

// A relative target 20 m long: the end-effectors can be at most 2.1 + 3 + 3 = 8.1 m apart.
// The file itself is well formed, so it parses; building the Simulation refuses it with a
// message naming the task and both distances.
void TestBadInput::reachability() {
  json j = sceneGood();
  j["tasks"][0]["target"] = {20.0, 0.0, 0.0};  // B's end-effector 20 m from A's, in A_e
  j["controller"]["solver"] = "pinv";
  Scene s = parseSceneJson(j, "unreachable").scene;
  std::string msg;
  try {
    Simulation sim(s);
  } catch (const Error& e) {
    msg = e.what();
  }
  qInfo("unreachable grasp -> %s", msg.c_str());
  QVERIFY(msg.find("tasks[0].target") != std::string::npos);
  QVERIFY(msg.find("cannot be reached") != std::string::npos);
  QVERIFY(msg.find("20.0") != std::string::npos);
  // A reachable target (0.5 m) is accepted and runs finite.
  j["tasks"][0]["target"] = {0.5, 0.0, 0.0};
  Simulation ok(parseSceneJson(j, "reachable").scene);
  for (int k = 0; k < 200; ++k) ok.step();
  QVERIFY(ok.q().allFinite());
}

// A live edit the controller cannot stack (18 task rows in one spatial level) is refused,
// and the simulation keeps the scene it had: a later target move and steps still work.
// (Found by the soak: the simulation used to take the scene before the controller refused.)
void TestBadInput::refusedLiveEditChangesNothing() {
  Simulation sim(loadScene(std::string(DAL_SCENES_DIR) + "/baxter_circle_case_III.json").scene);
  for (int k = 0; k < 10; ++k) sim.step();
  const Scene before = sim.scene();
  Scene bad = before;
  for (TaskSpec& t : bad.tasks)
    if (t.type == TaskType::Absolute) t.priority = 1;  // joins the relative task's 6 rows
  std::string msg;
  try {
    sim.setScene(bad);
  } catch (const Error& e) {
    msg = e.what();
  }
  qInfo("refused live edit -> %s", msg.c_str());
  QVERIFY(msg.find("18 task rows") != std::string::npos);
  QVERIFY(sim.scene() == before);
  sim.setTarget(sim.report().p_Ad + Vec3(0.01, 0, 0));
  for (int k = 0; k < 10; ++k) sim.step();
  QVERIFY(sim.q().allFinite());
  QCOMPARE(sim.steps(), 20);
}

// The bound itself (200 levels accepted, 201 refused, brackets in strings and comments
// not counted), and the readers the file catalogue cannot reach: a plain CSV's metadata
// JSON and a --set value.
void TestBadInput::nestingBoundEveryReader() {
  const auto nested = [](int n) { return std::string(n, '[') + std::string(n, ']'); };
  checkJsonNesting(nested(kMaxNestingDepth), "ok.json");
  checkJsonNesting("\"" + std::string(100000, '[') + "\"", "string.json");
  checkYamlNesting("a: '" + std::string(100000, '[') + "' # " + std::string(1000, '{') + "\n", "ok.yaml");
  checkYamlNesting("a: " + nested(kMaxNestingDepth - 1) + "\n", "ok.yaml");
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  QVERIFY(message([&] { checkJsonNesting(nested(kMaxNestingDepth + 1), "x.json"); }).find("x.json: line 1, column 201") == 0);
  QVERIFY(!message([&] { checkYamlNesting("a: " + nested(kMaxNestingDepth), "x.yaml"); }).empty());

  QTemporaryDir dir;
  const std::string csv = dir.filePath("t.csv").toStdString();
  std::ofstream(csv) << "time,q1\n0,0\n0.1,0.1\n";
  std::ofstream(csv + ".json") << nested(200000);
  const std::string m = message([&] { loadTrajectory(csv); });
  qInfo("csv metadata -> %s", m.c_str());
  QVERIFY2(m.find(csv + ".json: line 1, column 201: nested deeper") == 0, m.c_str());

  json scene = sceneGood();
  const std::string o = message([&] { applyOverride(scene, "sim.dt", nested(60000)); });
  qInfo("--set -> %s", o.c_str());
  QVERIFY2(o.find("--set sim.dt: line 1, column 201: nested deeper") == 0, o.c_str());
}

QTEST_APPLESS_MAIN(TestBadInput)
#include "test_bad_input.moc"
