#pragma once
// What the trajectory formats' readers and writers share (core/io/trajectory_*.cpp): number
// text both ways, line splitting, and the checks every importer makes. Not for other callers.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/io/trajectory_io.h"
#include "core/model/message_text.h"

namespace dal::trajectory_text {

constexpr double kPi = 3.14159265358979323846;
constexpr double kPositionTolerance = 1e-9;  // rad: a joint held exactly at its limit is fine
/// Importers reject absurd magnitudes, so that resampling and finite differences of an
/// accepted file stay finite.
constexpr double kMaxMagnitude = 1e6;  // rad, rad/s

extern const std::string kBaxterHeader;
constexpr const char* kTrajectoryMetaSchema = "dualarm-lab/trajectory-meta/1";

using text::trim;

/// Shortest text that reads back to the same double.
std::string num(double x);
std::string fixed(double x, int decimals);
/// A field as an error message quotes it: long ones are cut (a 400 kB field once filled
/// the message).
std::string shown(const std::string& field);
/// Strict number: the whole field must be a number (no trailing text).
bool parseNumber(const std::string& field, double& out);
std::vector<std::string> split(const std::string& line, char sep);
/// Lines with their 1-based numbers; a trailing '\r' is dropped.
std::vector<std::pair<int, std::string>> lines(const std::string& text);
std::string joinNames(const std::vector<std::string>& v);
/// Robot id from a joint list, for files that do not name the robot.
std::string robotFromNames(const std::vector<std::string>& names);
void setRateFromTimes(Trajectory& tr);
/// Time check shared by the importers: `where` names the line or point.
void requireAfter(const Trajectory& tr, double t, const std::string& where);
void requirePlausible(const TrajectoryPoint& p, const std::vector<std::string>& names, const std::string& where);
void requireNames(const Trajectory& tr, const std::vector<std::string>& expected, const std::string& format);
bool allHaveVelocity(const Trajectory& tr);
std::string numberList(const std::vector<double>& v, size_t from, size_t count);

}  // namespace dal::trajectory_text
