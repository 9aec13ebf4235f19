#include "core/io/trajectory_io.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>

#include "core/io/nesting.h"

#include "core/io/trajectory_text.h"

// ROS trajectory_msgs/JointTrajectory as YAML, one document per arm: the writer and the reader.

namespace dal {

using namespace trajectory_text;

std::string toRosYaml(const Trajectory& tr, const std::vector<RobotModel>& arms) {
  checkTrajectory(tr, "ROS YAML export");
  // Blocks of joints, one document each.
  std::vector<std::pair<size_t, size_t>> blocks;
  if (arms.empty()) {
    blocks.emplace_back(0, tr.joint_names.size());
  } else {
    size_t at = 0;
    for (const RobotModel& m : arms) {
      for (int i = 0; i < m.dof(); ++i)
        if (at + i >= tr.joint_names.size() || tr.joint_names[at + i] != m.joints[i].name)
          throw Error("ROS YAML export: trajectory joint " + std::to_string(at + i) + " is '" +
                      (at + i < tr.joint_names.size() ? tr.joint_names[at + i] : std::string("missing")) +
                      "', robot '" + m.id + "' expects '" + m.joints[i].name + "'");
      blocks.emplace_back(at, m.dof());
      at += m.dof();
    }
    if (at != tr.joint_names.size())
      throw Error("ROS YAML export: the arms have " + std::to_string(at) + " joints, the trajectory " +
                  std::to_string(tr.joint_names.size()));
  }
  // time_from_start has nanosecond resolution: it must still increase strictly.
  const double t0 = tr.points.front().t;
  std::vector<std::pair<long long, long long>> stamps;
  for (size_t k = 0; k < tr.points.size(); ++k) {
    const long long ns = std::llround((tr.points[k].t - t0) * 1e9);
    if (k > 0 && ns <= stamps.back().first * 1000000000LL + stamps.back().second)
      throw Error("ROS YAML export: points " + std::to_string(k - 1) + " and " + std::to_string(k) +
                  " are less than 1 ns apart");
    stamps.emplace_back(ns / 1000000000LL, ns % 1000000000LL);
  }
  const bool vel = allHaveVelocity(tr);
  std::string out;
  for (const auto& [from, count] : blocks) {
    out += "---\n";
    out += "header: {seq: 0, stamp: {secs: 0, nsecs: 0}, frame_id: ''}\n";
    out += "joint_names: [";
    for (size_t i = 0; i < count; ++i) out += (i ? ", " : "") + tr.joint_names[from + i];
    out += "]\npoints:\n";
    for (size_t k = 0; k < tr.points.size(); ++k) {
      const TrajectoryPoint& p = tr.points[k];
      out += "- positions: " + numberList(p.q, from, count) + "\n";
      if (vel) out += "  velocities: " + numberList(p.dq, from, count) + "\n";
      out += "  time_from_start: {secs: " + std::to_string(stamps[k].first) +
             ", nsecs: " + std::to_string(stamps[k].second) + "}\n";
    }
  }
  return out;
}

namespace {
// Walks the YAML events and builds nothing: lets the parser run without storing documents.
struct YamlEventSink : YAML::EventHandler {
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// yaml-cpp 0.7's LoadAll never ends when a complete top-level node is followed by ','
// ('"x",' or '{a: 1},': found by fuzz_trajectory, 2.3 GB after 28 s): the parser reports
// an empty document again and again without consuming the comma. Every document after the
// first needs a '---' or '...' line, so a text has at most markers + 1 documents; the
// events are counted first, up to that bound, without storing anything.
void checkDocumentCount(const std::string& text, const std::string& source) {
  size_t markers = 0;
  for (size_t i = 0; i + 2 < text.size(); ++i)
    if ((i == 0 || text[i - 1] == '\n') && (text.compare(i, 3, "---") == 0 || text.compare(i, 3, "...") == 0)) ++markers;
  std::istringstream in(text);
  YAML::Parser parser(in);
  YamlEventSink sink;
  size_t docs = 0;
  while (parser.HandleNextDocument(sink))
    if (++docs > markers + 1)
      throw Error(source + ": invalid YAML: text after the end of a document (a ',' after a top-level value?)");
}
}  // namespace

Trajectory parseRosYaml(const std::string& text, const std::string& source) {
  // yaml-cpp 0.7 (Debian 12) loops forever on some malformed input (found by
  // fuzz_trajectory: a line starting with ',' before a flow indicator; a tag '!' in a flow
  // mapping). A JointTrajectory file needs none of: control characters, tags, anchors,
  // aliases, lines starting with ','; they are refused before yaml-cpp sees the text.
  {
    size_t line = 1;
    bool line_start = true, token_start = true, comment = false;
    char quote = 0;
    for (size_t i = 0; i < text.size(); ++i) {
      const char c = text[i];
      const std::string at = source + ":" + std::to_string(line) + ": ";
      if (c == '\n') {
        ++line;
        line_start = token_start = true;
        comment = false;
        quote = 0;
        continue;
      }
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\r') {
        char hex[8];
        std::snprintf(hex, sizeof hex, "0x%02x", static_cast<unsigned char>(c));
        throw Error(at + "control character " + hex + " is not allowed");
      }
      // In a comment too: yaml-cpp takes a NUL for the end of the text and would drop the rest.
      if (comment) continue;
      if (quote) {
        if (c == quote) quote = 0;
        continue;
      }
      if (c == ' ' || c == '\t') {
        token_start = true;
        continue;
      }
      if (c == '#' && token_start) {  // comment: to the end of the line
        comment = true;
        continue;
      }
      if (line_start && c == ',')
        throw Error(at + "a line starting with ',' is not accepted (split flow sequences are not supported)");
      if (token_start && (c == '!' || c == '&' || c == '*'))
        throw Error(at + "YAML tags, anchors and aliases ('" + std::string(1, c) +
                    "') are not used by trajectory files");
      if ((c == '"' || c == '\'') && token_start) quote = c;
      line_start = false;
      token_start = c == '[' || c == '{' || c == ',' || c == ':' || c == '-';
    }
  }
  checkYamlNesting(text, source);
  std::vector<YAML::Node> docs;
  try {
    checkDocumentCount(text, source);
    docs = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    throw Error(source + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  if (docs.empty()) throw Error(source + ": no YAML document");
  Trajectory tr;
  try {  // node conversions throw YAML exceptions too
    std::set<std::string> seen;
    for (size_t d = 0; d < docs.size(); ++d) {
      const YAML::Node& doc = docs[d];
      const std::string atDoc = source + ": document " + std::to_string(d + 1);
      auto lineOf = [](const YAML::Node& n) { return " (line " + std::to_string(n.Mark().line + 1) + ")"; };
      if (!doc.IsMap()) throw Error(atDoc + ": expected a trajectory_msgs/JointTrajectory mapping");
      const YAML::Node names = doc["joint_names"];
      if (!names || !names.IsSequence() || names.size() == 0)
        throw Error(atDoc + ": joint_names is missing or not a list of names");
      const size_t first = tr.joint_names.size();
      for (const auto& n : names) {
        if (!n.IsScalar()) throw Error(atDoc + lineOf(n) + ": joint_names holds a non-name");
        const std::string s = n.as<std::string>();
        if (!seen.insert(s).second) throw Error(atDoc + lineOf(n) + ": joint '" + s + "' appears twice");
        tr.joint_names.push_back(s);
      }
      const size_t count = tr.joint_names.size() - first;
      const YAML::Node pts = doc["points"];
      if (!pts || !pts.IsSequence() || pts.size() == 0) throw Error(atDoc + ": points is missing or empty");
      if (d > 0 && pts.size() != tr.points.size())
        throw Error(atDoc + ": " + std::to_string(pts.size()) + " points, document 1 has " +
                    std::to_string(tr.points.size()) + " (all arms must share the times)");
      for (size_t k = 0; k < pts.size(); ++k) {
        const YAML::Node& p = pts[k];
        const std::string at = atDoc + ", point " + std::to_string(k) + lineOf(p);
        if (!p.IsMap()) throw Error(at + ": expected a mapping with positions and time_from_start");
        auto vector = [&](const char* key, bool required) {
          std::vector<double> v;
          const YAML::Node n = p[key];
          if (!n) {
            if (required) throw Error(at + ": " + key + " is missing");
            return v;
          }
          if (!n.IsSequence()) throw Error(at + ": " + key + " is not a list");
          if (n.size() != count)
            throw Error(at + ": " + key + " has " + std::to_string(n.size()) + " values for " +
                        std::to_string(count) + " joints");
          for (size_t i = 0; i < n.size(); ++i) {
            double x;
            if (!n[i].IsScalar() || !parseNumber(n[i].Scalar(), x) || !std::isfinite(x))
              throw Error(at + ": " + key + "[" + std::to_string(i) + "] (" + tr.joint_names[first + i] +
                          ") is not a finite number: '" + (n[i].IsScalar() ? shown(n[i].Scalar()) : "?") + "'");
            v.push_back(x);
          }
          return v;
        };
        const auto q = vector("positions", true);
        const auto dq = vector("velocities", false);
        const YAML::Node tfs = p["time_from_start"];
        if (!tfs || !tfs.IsMap()) throw Error(at + ": time_from_start {secs, nsecs} is missing");
        auto part = [&](const char* a, const char* b) {  // ROS 1 secs/nsecs or ROS 2 sec/nanosec
          const YAML::Node n = tfs[a] ? tfs[a] : tfs[b];
          double x;
          if (!n || !n.IsScalar() || !parseNumber(n.Scalar(), x) || x != std::floor(x) || x < 0)
            throw Error(at + ": time_from_start." + a + " is missing or not a non-negative integer");
          return x;
        };
        const double secs = part("secs", "sec"), nsecs = part("nsecs", "nanosec");
        if (nsecs >= 1e9) throw Error(at + ": time_from_start.nsecs " + num(nsecs) + " is not below 1e9");
        const double t = secs + nsecs * 1e-9;
        requirePlausible({t, q, dq}, std::vector<std::string>(tr.joint_names.begin() + first, tr.joint_names.end()), at);
        if (d == 0) {
          requireAfter(tr, t, at);
          tr.points.push_back({t, q, dq});
        } else {
          TrajectoryPoint& tp = tr.points[k];
          if (std::abs(tp.t - t) > 5e-10)
            throw Error(at + ": time " + num(t) + " s differs from document 1's " + num(tp.t) +
                        " s at this point (all arms must share the times)");
          if (tp.dq.empty() != dq.empty())
            throw Error(at + ": velocities given in one document and not in the other");
          tp.q.insert(tp.q.end(), q.begin(), q.end());
          tp.dq.insert(tp.dq.end(), dq.begin(), dq.end());
        }
      }
    }
  } catch (const YAML::Exception& e) {
    throw Error(source + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  tr.robot = robotFromNames(tr.joint_names);
  setRateFromTimes(tr);
  return tr;
}

}  // namespace dal
