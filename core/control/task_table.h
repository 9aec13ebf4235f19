#pragma once
// The one table of task types. Everything the tool says or does differently for a task
// type comes from its entry: the word in scene files, the name and equation the task panel
// shows, how many task rows it stacks into its level, and how it adds itself to its level
// in a control step. A new task type is an enum value (scene.h), one entry here, and its
// field reader and writer in scene_io.cpp (and its field checks in scene.cpp).
#include <span>
#include <string_view>

#include "core/model/scene.h"

namespace dal {

struct TaskBuild;  // a step's view of the controller for the builders (controller.h)

/// How the Equations dock writes a task's part of its level: for task rows, the Jacobian J,
/// the desired velocity x and the projector P onto their null space; for a joint-space task
/// (rows 0), its velocity q^+; with the equation numbers.
struct TaskSymbols {
  std::string_view J, x, P, q_plus, eq;
};

struct TaskKind {
  TaskType type;
  std::string_view word;      ///< scene files ("relative", "joint_limits", ...)
  std::string_view label;     ///< task panel
  std::string_view equation;  ///< task panel tooltip, with the thesis's equation numbers
  bool two_arms;              ///< only meaningful with two arms: skipped in a one-arm scene
  /// Task-space rows the task stacks into its level (0 for a joint-space velocity), so a
  /// scene whose level would not fit kMaxTaskRows is refused before any step.
  int (*rows)(const Scene& scene, const TaskSpec& task);
  /// Adds the task's rows and desired velocity, or its joint-space velocity, to the level
  /// being built (TaskBuild::lv), and its quantities to the step's report.
  void (*build)(TaskBuild& b, const TaskSpec& task);
  TaskSymbols symbols;
};

/// Every task type, in the order of the TaskType enum.
std::span<const TaskKind> taskKinds();
const TaskKind& taskKind(TaskType t);
/// The entry spelled `word` in scene files, or null.
const TaskKind* taskKindByWord(std::string_view word);

}  // namespace dal
