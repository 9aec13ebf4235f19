#include "core/io/trajectory_io.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/io/json_reader.h"

#include "core/io/trajectory_text.h"

// Plain CSV with its JSON metadata sidecar: the writers and the reader.

namespace dal {

using namespace trajectory_text;

std::string toPlainCsv(const Trajectory& tr) {
  checkTrajectory(tr, "CSV export");
  const bool vel = allHaveVelocity(tr);
  std::string out = "time";
  for (const auto& n : tr.joint_names) out += "," + n;
  if (vel)
    for (const auto& n : tr.joint_names) out += "," + n + ".dq";
  out += "\n";
  const double t0 = tr.points.front().t;
  for (const TrajectoryPoint& p : tr.points) {
    out += num(p.t - t0);
    for (double x : p.q) out += "," + num(x);
    if (vel)
      for (double x : p.dq) out += "," + num(x);
    out += "\n";
  }
  return out;
}

std::string toMetadataJson(const Trajectory& tr, const std::vector<RobotModel>& arms,
                           const std::vector<LimitViolation>& violations, bool forced) {
  using nlohmann::json;
  json j;
  j["schema"] = kTrajectoryMetaSchema;
  j["robot"] = tr.robot;
  j["scene"] = tr.scene;
  j["joint_names"] = tr.joint_names;
  j["units"] = {{"time", "s"}, {"position", "rad"}, {"velocity", "rad/s"}};
  j["rate_hz"] = tr.rate_hz;
  j["points"] = tr.points.size();
  j["duration"] = tr.points.empty() ? 0.0 : tr.points.back().t - tr.points.front().t;
  json limits = json::array();
  for (const RobotModel& m : arms)
    for (const JointSpec& s : m.joints) {
      json l{{"joint", s.name}, {"robot", m.id}, {"continuous", s.continuous}};
      if (std::isfinite(s.lower)) l["lower"] = s.lower;
      if (std::isfinite(s.upper)) l["upper"] = s.upper;
      if (std::isfinite(s.velocity)) l["velocity"] = s.velocity;
      limits.push_back(l);
    }
  j["limits"] = limits;
  json v = json::array();
  for (size_t i = 0; i < violations.size() && i < 20; ++i) {
    const auto& x = violations[i];
    v.push_back({{"point", x.point}, {"t", x.t}, {"joint", x.joint}, {"kind", x.kind},
                 {"value", x.value}, {"limit", x.limit}, {"excess", x.excess}});
  }
  j["validation"] = {{"ok", violations.empty()}, {"violations", violations.size()},
                     {"forced", forced}, {"first", v}};
  return j.dump(2) + "\n";
}

namespace {

// The sidecar toMetadataJson writes. Written by the program and read by it, so unknown and
// repeated keys are errors, as in robot files; what it writes for people and other tools
// (units, counts, limits, the validation) is not read back.
void readPlainCsvMetadata(const std::string& text, const std::string& where, Trajectory& tr) {
  JsonReader r(where, {"the metadata", KeyPolicy::Fail, KeyPolicy::Fail, {"note", "comment"}});
  const nlohmann::json j = parseJsonText(text, r);
  JsonObject o(r, j, "");
  if (const nlohmann::json* v = o.opt("schema"); v && readString(r, *v, "schema") != kTrajectoryMetaSchema)
    r.fail("schema", ": '" + v->get<std::string>() + "' is not supported (expected '" + kTrajectoryMetaSchema + "')");
  if (const nlohmann::json* v = o.opt("joint_names"); v && readStrings(r, *v, "joint_names") != tr.joint_names)
    r.fail("joint_names", " differ from the CSV header (" + joinNames(tr.joint_names) + ")");
  readString(r, o, "robot", tr.robot);
  readString(r, o, "scene", tr.scene);
  if (const nlohmann::json* v = o.opt("rate_hz")) {
    const double rate = readDouble(r, *v, "rate_hz");
    if (!(rate > 0)) r.fail("rate_hz", " must be > 0, got " + num(rate));
    tr.rate_hz = rate;
  }
  o.skip({"units", "points", "duration", "limits", "validation"});
  o.finish();
}

}  // namespace

Trajectory parsePlainCsv(const std::string& text, const std::string& source, const std::string& metadata_json) {
  const auto ls = lines(text);
  if (ls.empty()) throw Error(source + ":1: empty file (expected a header 'time,<joint>,...')");
  const auto header = split(ls[0].second, ',');
  if (header.empty() || header[0] != "time")
    throw Error(source + ":1: wrong header: the first column must be 'time', found '" + header[0] + "'");
  Trajectory tr;
  std::vector<std::string> vel;
  for (size_t c = 1; c < header.size(); ++c) {
    const std::string& h = header[c];
    if (h.empty()) throw Error(source + ":1: column " + std::to_string(c + 1) + " has no name");
    if (h.ends_with(".dq")) vel.push_back(h.substr(0, h.size() - 3));
    else if (!vel.empty())
      throw Error(source + ":1: column " + std::to_string(c + 1) + " ('" + h + "'): positions must come before the .dq columns");
    else tr.joint_names.push_back(h);
  }
  if (tr.joint_names.empty()) throw Error(source + ":1: wrong header: no joint columns");
  if (!vel.empty() && vel != tr.joint_names)
    throw Error(source + ":1: wrong header: the .dq columns must name the joints in order (" + joinNames(tr.joint_names) + ")");
  if (std::set<std::string>(tr.joint_names.begin(), tr.joint_names.end()).size() != tr.joint_names.size())
    throw Error(source + ":1: wrong header: a joint name appears twice");
  const size_t n = tr.joint_names.size();
  for (size_t l = 1; l < ls.size(); ++l) {
    const auto& [line, s] = ls[l];
    if (trim(s).empty()) continue;
    const std::string at = source + ":" + std::to_string(line);
    const auto f = split(s, ',');
    if (f.size() != header.size())
      throw Error(at + ": " + std::to_string(f.size()) + " columns, expected " + std::to_string(header.size()));
    std::vector<double> v(f.size());
    for (size_t c = 0; c < f.size(); ++c)
      if (!parseNumber(f[c], v[c]) || !std::isfinite(v[c]))
        throw Error(at + ": column " + std::to_string(c + 1) + " (" + header[c] + ") is not a finite number: '" + shown(f[c]) + "'");
    requireAfter(tr, v[0], at);
    TrajectoryPoint p;
    p.t = v[0];
    p.q.assign(v.begin() + 1, v.begin() + 1 + n);
    if (!vel.empty()) p.dq.assign(v.begin() + 1 + n, v.end());
    requirePlausible(p, tr.joint_names, at);
    tr.points.push_back(std::move(p));
  }
  if (tr.points.empty()) throw Error(source + ": no rows after the header");
  tr.robot = robotFromNames(tr.joint_names);
  setRateFromTimes(tr);
  if (!metadata_json.empty()) readPlainCsvMetadata(metadata_json, source + ".json", tr);
  return tr;
}

}  // namespace dal
