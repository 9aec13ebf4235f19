#include "core/io/scene_format.h"
// The fields of each task type beyond type, priority, enabled and gain, as the scene file
// writes them: one reader and one writer per type, side by side, found through kTaskFields.
// A new task type is a row here (and in kTaskKinds, core/control/task_table.cpp).

namespace dal::scene_format {

namespace {

// Readers.
void readArms(Ctx& c, JsonObject& o, TaskSpec& t) {
  if (const json* v = o.opt("arms")) t.arms = readInts(c, *v, o.at("arms"));
}
// "target": "initial" (the default) or an array of numbers; true when numbers were given.
bool readTarget(Ctx& c, JsonObject& o, std::vector<double>& target) {
  const json* v = o.opt("target");
  if (!v) return false;
  if (v->is_string()) {
    if (v->get<std::string>() != "initial") c.fail(o.at("target"), " must be \"initial\" or an array of numbers");
    return false;
  }
  target = readNumbers(c, *v, o.at("target"));
  return true;
}
void readRelativeFields(Ctx& c, JsonObject& o, TaskSpec& t) {
  if (readTarget(c, o, t.relative_target)) t.relative_from_initial = false;
}
void readAbsoluteFields(Ctx& c, JsonObject& o, TaskSpec& t) { t.path = readPath(c, o.req("path"), o.at("path")); }
void readObstacleFields(Ctx& c, JsonObject& o, TaskSpec& t) {
  readDouble(c, o, "threshold", t.threshold);
  readArms(c, o, t);
}
void readJointLimitFields(Ctx& c, JsonObject& o, TaskSpec& t) {
  readEnum(c, o, "rule", t.rule, kLimitRules);
  if (const json* v = o.opt("joints")) {
    for (size_t k = 0; k < readArray(c, *v, o.at("joints")).size(); ++k)
      t.joints.push_back(readCriticalJoint(c, (*v)[k], idx(o.at("joints"), k)));
  }
}
void readOrientationFields(Ctx& c, JsonObject& o, TaskSpec& t) { readTarget(c, o, t.orientation_target); }
void readFaultToleranceFields(Ctx& c, JsonObject& o, TaskSpec& t) {
  readArms(c, o, t);
  if (const json* v = o.opt("q_opt")) {
    for (size_t k = 0; k < readArray(c, *v, o.at("q_opt")).size(); ++k)
      t.q_opt.push_back(readNumbers(c, (*v)[k], idx(o.at("q_opt"), k)));
  }
}

// Writers.
void writeArms(const TaskSpec& t, Space, ojson& j) {
  if (!t.arms.empty()) j["arms"] = t.arms;
}
ojson writeTarget(const std::vector<double>& target, bool initial) {
  return initial ? ojson("initial") : numbers(target);
}
void writeRelativeFields(const TaskSpec& t, Space, ojson& j) {
  j["target"] = writeTarget(t.relative_target, t.relative_from_initial);
}
void writeAbsoluteFields(const TaskSpec& t, Space space, ojson& j) { j["path"] = writePath(t.path, space); }
void writeObstacleFields(const TaskSpec& t, Space space, ojson& j) {
  j["threshold"] = t.threshold;
  writeArms(t, space, j);
}
void writeJointLimitFields(const TaskSpec& t, Space, ojson& j) {
  j["rule"] = wordOf(kLimitRules, t.rule);
  ojson joints = ojson::array();
  for (const CriticalJoint& c : t.joints) {
    ojson e = ojson::object();
    e["arm"] = c.arm;
    e["joint"] = c.joint;
    e["limit"] = {c.limit_lower, c.limit_upper};
    e["threshold"] = {c.threshold_lower, c.threshold_upper};
    e["h"] = c.h;
    e["k"] = c.k;
    joints.push_back(e);
  }
  j["joints"] = joints;
}
void writeOrientationFields(const TaskSpec& t, Space, ojson& j) {
  j["target"] = writeTarget(t.orientation_target, t.orientation_target.empty());
}
void writeFaultToleranceFields(const TaskSpec& t, Space space, ojson& j) {
  writeArms(t, space, j);
  if (!t.q_opt.empty()) {
    ojson q = ojson::array();
    for (const auto& v : t.q_opt) q.push_back(numbers(v));
    j["q_opt"] = q;
  }
}

// Each task type's reader and writer, in the order of TaskType (the task table's order).
struct TaskFields {
  TaskType type;
  void (*read)(Ctx&, JsonObject&, TaskSpec&);
  void (*write)(const TaskSpec&, Space, ojson&);
};
constexpr TaskFields kTaskFields[] = {
    {TaskType::Relative, readRelativeFields, writeRelativeFields},
    {TaskType::Absolute, readAbsoluteFields, writeAbsoluteFields},
    {TaskType::Obstacle, readObstacleFields, writeObstacleFields},
    {TaskType::JointLimits, readJointLimitFields, writeJointLimitFields},
    {TaskType::Manipulability, readArms, writeArms},
    {TaskType::MidRange, readArms, writeArms},
    {TaskType::FaultTolerance, readFaultToleranceFields, writeFaultToleranceFields},
    {TaskType::Orientation, readOrientationFields, writeOrientationFields},
};
static_assert(oneEntryPerTaskType(kTaskFields), "a reader and a writer per TaskType, in its order");
const TaskFields& taskFields(TaskType t) { return kTaskFields[static_cast<size_t>(t)]; }

}  // namespace

void readTaskFields(Ctx& c, JsonObject& o, TaskSpec& t) { taskFields(t.type).read(c, o, t); }
void writeTaskFields(const TaskSpec& t, Space space, ojson& j) { taskFields(t.type).write(t, space, j); }

}  // namespace dal::scene_format
