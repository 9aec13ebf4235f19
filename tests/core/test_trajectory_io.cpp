// Trajectory formats: exact syntax, round trips, resampling, the limit check that guards an
// export, atomic writing, and errors that name the place in bad files.
#include <QtTest>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/common/error_text.h"
#include "core/io/atomic_file.h"
#include "core/io/robot_io.h"
#include "core/export/trajectory_export.h"
#include "core/io/trajectory_io.h"

using namespace dal;
namespace fs = std::filesystem;

namespace {

const std::string kData = DAL_TEST_DATA_DIR "/trajectories/";

using dal::testing::errorOf;

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::vector<std::string> splitLines(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

int columns(const std::string& line) { return 1 + static_cast<int>(std::count(line.begin(), line.end(), ',')); }

/// A smooth joint motion inside the limits of `arms` (mid-range plus a small sine).
Trajectory smooth(const std::vector<RobotModel>& arms, const std::string& robot, int points, double dt,
                  double t0 = 0, bool velocities = true) {
  Trajectory tr;
  tr.robot = robot;
  tr.rate_hz = 1 / dt;
  std::vector<JointSpec> js;
  for (const auto& m : arms) js.insert(js.end(), m.joints.begin(), m.joints.end());
  for (const auto& j : js) tr.joint_names.push_back(j.name);
  for (int k = 0; k < points; ++k) {
    TrajectoryPoint p;
    p.t = t0 + k * dt;
    for (size_t i = 0; i < js.size(); ++i) {
      const double mid = js[i].continuous ? 0.0 : 0.5 * (js[i].lower + js[i].upper);
      const double w = 0.5 + 0.1 * i, a = 0.2;
      p.q.push_back(mid + a * std::sin(w * (p.t - t0) + i));
      if (velocities) p.dq.push_back(a * w * std::cos(w * (p.t - t0) + i));
    }
    tr.points.push_back(p);
  }
  return tr;
}

double maxDiff(const Trajectory& a, const Trajectory& b, double t_shift = 0) {
  double m = 0;
  if (a.points.size() != b.points.size() || a.joint_names != b.joint_names) return 1e300;
  for (size_t k = 0; k < a.points.size(); ++k) {
    m = std::max(m, std::abs(a.points[k].t - t_shift - b.points[k].t));
    for (size_t i = 0; i < a.points[k].q.size(); ++i) m = std::max(m, std::abs(a.points[k].q[i] - b.points[k].q[i]));
    if (!a.points[k].dq.empty() && !b.points[k].dq.empty())
      for (size_t i = 0; i < a.points[k].dq.size(); ++i)
        m = std::max(m, std::abs(a.points[k].dq[i] - b.points[k].dq[i]));
  }
  return m;
}

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("dal_traj_" + std::to_string(::getpid()) + "_" + std::to_string(rand()));
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string operator/(const std::string& f) const { return (path / f).string(); }
  int entries() const { return static_cast<int>(std::distance(fs::directory_iterator(path), fs::directory_iterator())); }
};

}  // namespace

class TestTrajectoryIo : public QObject {
  Q_OBJECT
  std::vector<RobotModel> baxter, lwr, jaco;

 private slots:
  void initTestCase() {
    baxter = {loadRobotModel("baxter_left"), loadRobotModel("baxter_right")};
    lwr = {loadRobotModel("lwr4plus")};
    jaco = {loadRobotModel("jaco2")};
  }

  void baxterCsvSyntaxAndRoundTrip() {
    const Trajectory tr = smooth(baxter, "baxter", 50, 0.01, /*t0=*/0.5, false);
    const std::string csv = toBaxterCsv(tr);
    const auto ls = splitLines(csv);
    QCOMPARE(ls[0], std::string("time,left_s0,left_s1,left_e0,left_e1,left_w0,left_w1,left_w2,left_gripper,"
                                "right_s0,right_s1,right_e0,right_e1,right_w0,right_w1,right_w2,right_gripper"));
    QCOMPARE(int(ls.size()), 51);
    for (size_t l = 1; l < ls.size(); ++l) QCOMPARE(columns(ls[l]), 17);
    QVERIFY(ls[1].starts_with("0,"));  // time from 0
    QVERIFY(has(ls[1], ",100,"));      // left gripper open
    QVERIFY(ls[1].ends_with(",100"));  // right gripper open
    QVERIFY(has(toBaxterCsv(tr, 0), ",0,"));
    const Trajectory back = parseBaxterCsv(csv, "mem.csv");
    QCOMPARE(back.robot, std::string("baxter"));
    QVERIFY(maxDiff(tr, back, 0.5) < 1e-9);
    QVERIFY(std::abs(back.rate_hz - 100) < 1e-6);
    // Not a Baxter trajectory.
    QVERIFY(has(errorOf([&] { toBaxterCsv(smooth(lwr, "lwr4plus", 3, 0.01)); }), "left_s0"));
  }

  void rosYamlSyntaxAndRoundTrip() {
    Trajectory tr = smooth(baxter, "baxter", 20, 0.25);
    const std::string y = toRosYaml(tr, baxter);
    const auto docs = YAML::LoadAll(y);
    QCOMPARE(int(docs.size()), 2);  // one JointTrajectory per arm
    QCOMPARE(docs[0]["joint_names"][0].as<std::string>(), std::string("left_s0"));
    QCOMPARE(docs[1]["joint_names"][6].as<std::string>(), std::string("right_w2"));
    QCOMPARE(docs[0]["header"]["frame_id"].as<std::string>(), std::string(""));
    QCOMPARE(docs[0]["header"]["stamp"]["secs"].as<int>(), 0);
    QCOMPARE(int(docs[1]["points"].size()), 20);
    const YAML::Node p5 = docs[1]["points"][5];
    QCOMPARE(int(p5["positions"].size()), 7);
    QCOMPARE(int(p5["velocities"].size()), 7);
    QCOMPARE(p5["time_from_start"]["secs"].as<int>(), 1);
    QCOMPARE(p5["time_from_start"]["nsecs"].as<int>(), 250000000);
    QCOMPARE(p5["positions"][3].as<double>(), tr.points[5].q[7 + 3]);
    QVERIFY(has(y, "header: {seq: 0, stamp: {secs: 0, nsecs: 0}, frame_id: ''}\n"));
    for (int k = 1; k < 20; ++k) {  // strictly increasing time_from_start
      const auto a = docs[0]["points"][k - 1]["time_from_start"], b = docs[0]["points"][k]["time_from_start"];
      QVERIFY(a["secs"].as<long>() * 1000000000L + a["nsecs"].as<long>() <
              b["secs"].as<long>() * 1000000000L + b["nsecs"].as<long>());
    }
    const Trajectory back = parseRosYaml(y, "mem.yaml");
    QCOMPARE(back.robot, std::string("baxter"));
    QVERIFY(maxDiff(tr, back) < 1e-9);
    // Without velocities the key is left out; a single arm is one document.
    const Trajectory j = smooth(jaco, "jaco2", 5, 0.01, 0, false);
    const std::string yj = toRosYaml(j, jaco);
    QVERIFY(!has(yj, "velocities") && YAML::LoadAll(yj).size() == 1);
    QVERIFY(maxDiff(j, parseRosYaml(yj, "j.yaml")) < 1e-9);
    // The example of hardware.md reads as written.
    const Trajectory ex = loadTrajectory(kData + "ros_lwr_example.yaml");
    QCOMPARE(ex.robot, std::string("lwr4plus"));
    QCOMPARE(ex.points[0].q[3], -1.0);
    QCOMPARE(ex.points[0].t, 1.0);
    // Names that do not fit the arms.
    QVERIFY(has(errorOf([&] { toRosYaml(tr, lwr); }), "lwr_a1_joint"));
  }

  void krlSyntaxAndRoundTrip() {
    Trajectory tr;
    tr.robot = "lwr4plus";
    tr.joint_names = lwrJointNames();
    const double d = M_PI / 180;
    // physical order A1, A2, E1, A3, A4, A5, A6
    tr.points.push_back({0.0, {0, 30 * d, 10 * d, -60 * d, 0, 45 * d, -5 * d}, {}});
    tr.points.push_back({0.5, {1 * d, 31 * d, 11 * d, -61 * d, 2 * d, 46 * d, -6 * d}, {}});
    const std::string krl = toKrl(tr);
    const auto ls = splitLines(krl);
    QCOMPARE(ls.front(), std::string("DEF replay( )"));
    QCOMPARE(ls.back(), std::string("END"));
    QVERIFY(has(krl, "UNVERIFIED") && has(krl, "E6AXIS target with E1"));
    std::vector<std::string> ptp;
    for (const auto& l : ls)
      if (l.find("PTP") != std::string::npos && l.find(';') > l.find("PTP")) ptp.push_back(l);
    QCOMPARE(int(ptp.size()), 2);
    QCOMPARE(ptp[0], std::string("  PTP {E6AXIS: A1 0.000000, A2 30.000000, A3 -60.000000, A4 0.000000, "
                                 "A5 45.000000, A6 -5.000000, E1 10.000000} C_PTP ; t 0"));
    QCOMPARE(ptp[1], std::string("  PTP {E6AXIS: A1 1.000000, A2 31.000000, A3 -61.000000, A4 2.000000, "
                                 "A5 46.000000, A6 -6.000000, E1 11.000000} ; t 0.5"));
    const Trajectory back = parseKrl(krl, "mem.src");
    QCOMPARE(back.joint_names, lwrJointNames());
    QVERIFY(maxDiff(tr, back) < 1e-9);
    // A smooth trajectory returns to the printed precision: 5e-7 deg.
    const Trajectory s = smooth(lwr, "lwr4plus", 30, 0.01);
    QVERIFY(maxDiff(s, parseKrl(toKrl(s), "s.src")) < 0.5e-6 * d + 1e-15);
    QVERIFY(has(errorOf([&] { toKrl(smooth(jaco, "jaco2", 3, 0.01)); }), "lwr_e1_joint"));
  }

  void plainCsvWithMetadata() {
    TempDir dir;
    Trajectory tr = smooth(lwr, "lwr4plus", 40, 0.01);
    tr.scene = "case_5_1";
    std::string report;
    exportTrajectory(tr, "csv", dir / "run.csv", lwr, false, report);
    QVERIFY2(has(report, "40 points"), report.c_str());
    const std::string csv = readFile(dir / "run.csv");
    QVERIFY(csv.starts_with("time,lwr_a1_joint,lwr_a2_joint,lwr_e1_joint,lwr_a3_joint,lwr_a4_joint,lwr_a5_joint,"
                            "lwr_a6_joint,lwr_a1_joint.dq,"));
    QCOMPARE(columns(splitLines(csv)[1]), 15);
    const auto meta = nlohmann::json::parse(readFile(dir / "run.csv.json"));
    QCOMPARE(meta["robot"].get<std::string>(), std::string("lwr4plus"));
    QCOMPARE(meta["scene"].get<std::string>(), std::string("case_5_1"));
    QCOMPARE(meta["units"]["position"].get<std::string>(), std::string("rad"));
    QCOMPARE(meta["rate_hz"].get<double>(), 100.0);
    QCOMPARE(meta["limits"][1]["upper"].get<double>(), lwr[0].joints[1].upper);
    QCOMPARE(meta["validation"]["ok"].get<bool>(), true);
    QCOMPARE(meta["validation"]["forced"].get<bool>(), false);
    const Trajectory back = loadTrajectory(dir / "run.csv");
    QCOMPARE(back.scene, std::string("case_5_1"));
    QCOMPARE(back.robot, std::string("lwr4plus"));
    QVERIFY(maxDiff(tr, back) < 1e-9);
    // Every format through the files and auto-detection.
    for (const auto& [fmt, file, arms, robot] :
         {std::tuple{"baxter-csv", "b.csv", baxter, "baxter"}, std::tuple{"ros-yaml", "r.yaml", jaco, "jaco2"},
          std::tuple{"krl", "k.src", lwr, "lwr4plus"}}) {
      const Trajectory t = smooth(arms, robot, 10, 0.01, 0, std::string(fmt) != "baxter-csv");
      exportTrajectory(t, fmt, dir / file, arms, false, report);
      const Trajectory b = loadTrajectory(dir / file);
      QCOMPARE(b.robot, std::string(robot));
      QVERIFY2(maxDiff(t, b) < 1e-8, fmt);
    }
    // A mismatching metadata file is named.
    QVERIFY(has(errorOf([&] { parsePlainCsv(csv, "x.csv", R"({"joint_names": ["a"]})"); }), "x.csv.json"));
    // The metadata is read by the one JSON reader, refusing what it does not know (a misspelt
    // rate_hz would silently give the CSV's rate) and keys written twice.
    const std::string meta_text = readFile(dir / "run.csv.json");
    QCOMPARE(parsePlainCsv(csv, "x.csv", meta_text).rate_hz, 100.0);
    QCOMPARE(errorOf([&] { parsePlainCsv(csv, "x.csv", R"({"rate_hz": 50, "rate": 100})"); }),
             std::string("x.csv.json: rate: unknown key (expected one of: schema, joint_names, robot, scene, rate_hz, "
                         "units, points, duration, limits, validation)"));
    QVERIFY(has(errorOf([&] { parsePlainCsv(csv, "x.csv", R"({"robot": "a", "robot": "b"})"); }),
                "x.csv.json: robot: duplicate key"));
    QVERIFY(has(errorOf([&] { parsePlainCsv(csv, "x.csv", R"({"rate_hz": -1})"); }), "x.csv.json: rate_hz must be > 0"));
    QVERIFY(has(errorOf([&] { parsePlainCsv(csv, "x.csv", R"({"robot": 3})"); }),
                "x.csv.json: robot must be a string, got number"));
  }

  // The format table (issue 25 point 3) is what loading and exporting go by: every entry's
  // writer and reader round-trip through exportTrajectory / loadTrajectory("auto") on its
  // own first extension, detection names the entry, and the file globs list every extension.
  void formatTableIsTheOnePlace() {
    TempDir d;
    QCOMPARE(int(trajectoryFormatTable().size()), int(trajectoryFormats().size()));
    for (const TrajectoryFormat& f : trajectoryFormatTable()) {
      QVERIFY2(!f.extensions.empty() && f.detect && f.read && f.write && !f.label.empty() && !f.carries.empty(),
               f.name.c_str());
      QCOMPARE(findTrajectoryFormat(f.name), &f);
      for (const std::string& e : f.extensions) QVERIFY2(trajectoryFileGlobs().find("*" + e) != std::string::npos, e.c_str());
      const bool two = f.name == "baxter-csv" || f.name == "ros-yaml";
      const auto& arms = two ? baxter : f.name == "krl" ? lwr : jaco;
      const Trajectory tr = smooth(arms, two ? "baxter" : f.name == "krl" ? "lwr4plus" : "jaco2", 20, 0.01);
      const std::string path = d / ("t_" + f.name + f.extensions.front());
      std::string report;
      exportTrajectory(tr, f.name, path, arms, false, report);
      QVERIFY2(has(report, f.name), report.c_str());
      QCOMPARE(fs::exists(path + ".json"), f.sidecar);
      QCOMPARE(trajectoryFormatOf(path, readFile(path)).name, f.name);
      const Trajectory back = loadTrajectory(path);
      QVERIFY2(maxDiff(tr, back) < 1e-6, f.name.c_str());  // KRL writes degrees with 6 decimals
    }
    QVERIFY(findTrajectoryFormat("mp4") == nullptr);
    QVERIFY(has(errorOf([&] { trajectoryFormatOf("x.txt", ""); }), trajectoryFileGlobs()));
  }

  void resampling() {
    Trajectory tr;
    tr.joint_names = {"q1", "q2"};
    tr.points = {{2.0, {0, 1}, {}}, {2.5, {0.5, 1}, {}}, {3.0, {1.0, 0}, {}}};
    const Trajectory r = resample(tr, 100);
    QCOMPARE(int(r.points.size()), 101);
    QCOMPARE(r.points.front().t, 0.0);
    QVERIFY(std::abs(r.points.back().t - 1.0) < 1e-12);
    QCOMPARE(r.rate_hz, 100.0);
    for (const auto& p : r.points) {
      QVERIFY(std::abs(p.q[0] - p.t) < 1e-12);  // q1 = t - 2 is linear
      QVERIFY(std::abs(p.dq[0] - 1.0) < 1e-9);  // finite differences of a straight line
    }
    QVERIFY(std::abs(r.points[75].q[1] - 0.5) < 1e-12);
    // The last point is kept when it falls between samples: 0, 1/3, 2/3, 1 (s), then 1.1.
    tr.points.back().t = 3.1;
    const Trajectory r3 = resample(tr, 3);
    QCOMPARE(int(r3.points.size()), 5);
    QCOMPARE(r3.points.back().q, tr.points.back().q);
    QVERIFY(has(errorOf([&] { resample(tr, 0); }), "rate"));
  }

  void strictlyIncreasingTime() {
    Trajectory tr = smooth(lwr, "lwr4plus", 5, 0.01);
    tr.points[3].t = tr.points[2].t;
    const std::string e = errorOf([&] { checkTrajectory(tr, "run"); });
    QVERIFY2(has(e, "point 3") && has(e, "increase strictly"), e.c_str());
    for (const char* f : {"baxter-csv", "ros-yaml", "krl", "csv"}) {
      std::string report;
      QVERIFY(!errorOf([&] { exportTrajectory(tr, f, "/tmp/never_written", lwr, true, report); }).empty());
    }
    QVERIFY(!fs::exists("/tmp/never_written"));
  }

  void violatingTrajectoryIsRefusedUnlessForced() {
    TempDir dir;
    Trajectory tr = smooth(lwr, "lwr4plus", 20, 0.01, 0, false);
    const double upper = lwr[0].joints[1].upper;  // A2: 120 deg
    for (int k = 12; k < 15; ++k) tr.points[k].q[1] = upper + 0.05;
    const std::string path = dir / "out.src";
    writeFileAtomic(path, "old contents\n");
    std::string report = "unchanged";
    const std::string e = errorOf([&] { exportTrajectory(tr, "krl", path, lwr, false, report); });
    QVERIFY2(has(e, "refused") && has(e, "lwr_a2_joint") && has(e, "point 12") && has(e, "t = 0.120") &&
                 has(e, "by 0.0500 rad"),
             e.c_str());
    QVERIFY2(has(e, "velocity"), e.c_str());  // the jump up to the limit is far too fast as well
    QCOMPARE(readFile(path), std::string("old contents\n"));
    QCOMPARE(dir.entries(), 1);  // no temporary left behind
    const auto v = checkLimits(tr, lwr, 0.01);
    QVERIFY(std::count_if(v.begin(), v.end(), [](auto& x) { return x.kind == "position"; }) == 3);
    QCOMPARE(v.front().joint, std::string("lwr_a2_joint"));
    QVERIFY(std::abs(v.front().excess - 0.05) < 1e-12);

    exportTrajectory(tr, "krl", path, lwr, true, report);
    QVERIFY2(has(report, "FORCED") && has(report, "lwr_a2_joint"), report.c_str());
    QVERIFY(parseKrl(readFile(path), path).points.size() == 20);
    // A forced csv export records it in the metadata.
    exportTrajectory(tr, "csv", dir / "f.csv", lwr, true, report);
    const auto meta = nlohmann::json::parse(readFile(dir / "f.csv.json"));
    QCOMPARE(meta["validation"]["forced"].get<bool>(), true);
    QVERIFY(meta["validation"]["violations"].get<int>() >= 3);

    // Velocity alone: a joint twice as fast as its bound.
    Trajectory fast = smooth(jaco, "jaco2", 3, 0.1);
    fast.points[1].dq[0] = 2 * jaco[0].joints[0].velocity;
    const auto fv = checkLimits(fast, jaco, 0.01);
    QCOMPARE(int(fv.size()), 1);
    QCOMPARE(fv[0].kind, std::string("velocity"));
    QCOMPARE(fv[0].point, 1);
  }

  // The summary's "largest" entries: the worst of each kind in its own unit. A ratio to the
  // limit used to rank a tiny excess over a near-zero negative limit first.
  void describeNamesTheWorstOfEachKind() {
    std::vector<LimitViolation> v;
    for (int k = 0; k < 8; ++k)
      v.push_back({k, 0.01 * k, "right_e1", "position", -0.05 - 0.01 * k, -0.05, 0.01 * k + 0.001});
    v.push_back({9, 0.09, "left_e1", "velocity", 3.9, 1.5, 2.4});
    v.push_back({10, 0.10, "left_e1", "velocity", 1.6, 1.5, 0.1});
    const std::string d = describeViolations(v, 2);
    QVERIFY2(has(d, "10 limit violations at 10 points") && has(d, "... and 8 more; the largest:"), d.c_str());
    const std::string tail = d.substr(d.find("the largest:"));
    QVERIFY2(has(tail, "point 7 (t = 0.070 s): right_e1 position") && has(tail, "by 0.0710 rad"), tail.c_str());
    QVERIFY2(has(tail, "point 9 (t = 0.090 s): left_e1 velocity") && has(tail, "by 2.4000 rad/s"), tail.c_str());
    QVERIFY2(!has(tail, "point 0 "), tail.c_str());
  }

  void atomicWrites() {
    TempDir dir;
    const Trajectory tr = smooth(lwr, "lwr4plus", 5, 0.01);
    std::string report;
    const std::string missing = dir / "no/such/dir/out.csv";
    const std::string e = errorOf([&] { exportTrajectory(tr, "csv", missing, lwr, false, report); });
    QVERIFY2(has(e, missing), e.c_str());
    QCOMPARE(dir.entries(), 0);
    const std::string f = errorOf([&] { exportTrajectory(tr, "fbx", dir / "x", lwr, false, report); });
    QVERIFY2(has(f, "'fbx'") && has(f, "baxter-csv") && has(f, "ros-yaml") && has(f, "krl") && has(f, "csv"),
             f.c_str());
    QCOMPARE(dir.entries(), 0);
  }

  void badFilesNameThePlace() {
    struct Case {
      const char* file;
      std::vector<std::string> parts;
      const char* format = "auto";
    };
    const std::vector<Case> cases{
        {"baxter_decreasing_time.csv", {":4:", "0.01", "increase strictly"}},
        // Auto-detection would read it as a plain CSV: it is not Baxter's header.
        {"baxter_wrong_header.csv", {":1:", "wrong header", "column 9", "left_gripper"}, "baxter-csv"},
        {"baxter_nan.csv", {":3:", "left_e1", "finite"}},
        {"baxter_wrong_columns.csv", {":3:", "16 columns, expected 17"}},
        {"ros_wrong_joint_count.yaml", {"point 1", "line 6", "6 values for 7 joints"}},
        {"ros_repeated_time.yaml", {"point 1", "increase strictly"}},
        {"krl_missing_e1.src", {":3:", "E1 is missing"}},
        {"plain_nan.csv", {":3:", "q2", "finite"}},
    };
    for (const Case& c : cases) {
      const std::string e = errorOf([&] { loadTrajectory(kData + c.file, c.format); });
      QVERIFY2(has(e, c.file), (std::string(c.file) + ": " + e).c_str());
      for (const auto& p : c.parts) QVERIFY2(has(e, p), (std::string(c.file) + ": '" + p + "' not in: " + e).c_str());
    }
    QVERIFY(has(errorOf([] { loadTrajectory("/nonexistent/x.csv"); }), "/nonexistent/x.csv"));
    QVERIFY(has(errorOf([] { loadTrajectory(kData + "plain_nan.csv", "vrml"); }), "valid"));
    QVERIFY(has(errorOf([] { parseKrl("PTP {E6AXIS: A1 0}\n", "k.src"); }), "k.src:1:"));
  }
};

QTEST_APPLESS_MAIN(TestTrajectoryIo)
#include "test_trajectory_io.moc"
