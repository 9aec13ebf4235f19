#pragma once
// Robot model files (resources/robots/*.json): DH tables, limits, joint names, sources.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/io/data_dirs.h"  // robotsDir()
#include "core/model/robot_model.h"

namespace dal {

/// Parses a robot model from JSON with the one JSON reader (core/io/json_reader.h): errors
/// name `where` and the path (`joints[1].dh.a`); an unknown key is an error, "note",
/// "source" and "comment" may annotate any object. loadRobotModel also refuses keys written
/// twice.
RobotModel parseRobotModel(const nlohmann::json& j, const std::string& where);
nlohmann::json robotModelToJson(const RobotModel& m);

/// Loads by id ("lwr4plus" -> <robots dir>/lwr4plus.json) or by path (contains '/' or
/// ends in .json); a path ending in .urdf is imported (core/io/urdf_io.h, default chain). Throws dal::Error for an unknown id, listing the known ones.
RobotModel loadRobotModel(const std::string& idOrPath);

/// Ids of the model files in the robots directory.
std::vector<std::string> knownRobots();

}  // namespace dal
