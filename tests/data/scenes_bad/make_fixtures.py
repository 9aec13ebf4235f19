#!/usr/bin/env python3
"""Writes the bad-scene fixtures of tests/core/test_scene_io.cpp: each is a small valid
dual-arm planar scene with one thing broken. Run from this directory after changing it;
the expected messages live in the test's table."""
import copy
import json


def base():
    return {
        "schema": "dualarm-lab/scene/1",
        "name": "bad_fixture",
        "arms": [
            {"name": "A", "robot": "planar",
             "links": [{"length": 1.0}, {"length": 1.0}, {"length": 1.0}],
             "base": {"x": 0, "y": 0, "theta": 0}, "q0": [0.5, 0.5, 0.5],
             "joints": [None, {"lower": -1.7, "upper": 3.14}]},
            {"name": "B", "robot": "planar",
             "links": [{"length": 1.0}, {"length": 1.0}, {"length": 1.0}],
             "base": {"x": 3, "y": 0, "theta": 3.14159}, "q0": [-0.5, -0.5, -0.5]},
        ],
        "master": 0,
        "obstacles": [{"name": "bottle", "shape": "circle", "center": [1.5, 2.0], "radius": 0.1}],
        "tasks": [
            {"type": "relative", "priority": 1, "gain": 10},
            {"type": "absolute", "priority": 2, "gain": 5,
             "path": {"kind": "line", "from": [1, 1.5], "to": [2, 1.5], "speed": 0.1}},
            {"type": "joint_limits", "priority": 3,
             "joints": [{"arm": 0, "joint": 1, "limit": [-1.7, 3.0], "threshold": [-1.5, 2.8], "h": 20}]},
        ],
        "faults": [{"time": 5, "arm": 0, "joint": 0, "type": "pljtf", "reduction": 0.5}],
        "sim": {"dt": 0.001, "duration": 10},
        "expectations": {"max_relative_position_error": {"max": 1e-4}},
    }


def bad(name, change):
    s = base()
    change(s)
    with open(name + ".json", "w") as f:
        json.dump(s, f, indent=2)
        f.write("\n")


def setp(path, value):
    """path like ["arms", 1, "links", 2, "length"]"""
    def change(s):
        cur = s
        for k in path[:-1]:
            cur = cur[k]
        cur[path[-1]] = value
    return change


def delete(path):
    def change(s):
        cur = s
        for k in path[:-1]:
            cur = cur[k]
        del cur[path[-1]]
    return change


bad("link_length", setp(["arms", 1, "links", 2, "length"], -0.5))
bad("link_width", setp(["arms", 0, "links", 0, "width"], 0))
bad("links_empty", setp(["arms", 0, "links"], []))
bad("too_many_links", setp(["arms", 0, "links"], [{"length": 0.1}] * 13))
bad("links_on_robot_file", setp(["arms", 0, "robot"], "lwr4plus_planar"))
bad("unknown_robot", setp(["arms", 0, "robot"], "no_such_robot"))
bad("missing_links", delete(["arms", 0, "links"]))
bad("missing_q0", delete(["arms", 0, "q0"]))
bad("missing_name", delete(["name"]))
bad("q0_length", setp(["arms", 0, "q0"], [0.5, 0.5]))
bad("q0_outside_limits", setp(["arms", 0, "q0"], [0.5, 3.2, 0.5]))
bad("q0_type", setp(["arms", 0, "q0", 2], "0.5"))
bad("orientation_word", setp(["arms", 0, "orientation"], "fixed"))
bad("duplicate_arm_names", setp(["arms", 1, "name"], "A"))
bad("joint_lower_gt_upper", setp(["arms", 0, "joints", 1], {"lower": 2, "upper": 1}))
bad("joint_velocity_zero", setp(["arms", 0, "joints", 0], {"velocity": 0}))
bad("joint_overrides_too_many", setp(["arms", 0, "joints"], [None, None, None, None]))
bad("three_arms", lambda s: s["arms"].append(copy.deepcopy(s["arms"][1])))
bad("no_arms", setp(["arms"], []))
bad("master_out_of_range", setp(["master"], 2))
bad("master_not_integer", setp(["master"], 0.5))
bad("object_radius", setp(["object"], {"shape": "circle", "radius": 0}))
bad("object_shape", setp(["object"], {"shape": "triangle"}))
bad("obstacle_radius", setp(["obstacles", 0, "radius"], -0.1))
bad("obstacle_center_z", setp(["obstacles", 0, "center"], [1.5, 2.0, 0.5]))
bad("obstacle_center_short", setp(["obstacles", 0, "center"], [1.5]))
bad("too_many_obstacles", setp(["obstacles"], [
    {"shape": "circle", "center": [0.1 * i, 3.0], "radius": 0.01} for i in range(65)]))
bad("task_type", setp(["tasks", 0, "type"], "relatve"))
bad("priority_zero", setp(["tasks", 0, "priority"], 0))
bad("gain_type", setp(["tasks", 0, "gain"], "fast"))
bad("gain_negative", setp(["tasks", 1, "gain"], -1))
bad("relative_target_size", setp(["tasks", 0, "target"], [0.1, 0.2]))
bad("relative_one_arm", lambda s: (s["arms"].pop(), s.update(faults=[])))
bad("line_missing_to", delete(["tasks", 1, "path", "to"]))
bad("line_speed_zero", setp(["tasks", 1, "path", "speed"], 0))
bad("absolute_without_path", delete(["tasks", 1, "path"]))
bad("hold_without_target", setp(["tasks", 1, "path"], {"kind": "hold"}))
bad("circle_period", setp(["tasks", 1, "path"], {"kind": "circle", "center": [1, 1], "radius": 0.2, "period": 0}))
bad("waypoint_times", setp(["tasks", 1, "path"], {"kind": "waypoints",
    "points": [[1, 1], [1.2, 1], [1.4, 1]], "times": [0, 1, 1]}))
bad("waypoint_count", setp(["tasks", 1, "path"], {"kind": "waypoints",
    "points": [[1, 1], [1.2, 1]], "times": [0, 1, 2]}))
bad("critical_joint_index", setp(["tasks", 2, "joints", 0, "joint"], 5))
bad("critical_arm_index", setp(["tasks", 2, "joints", 0, "arm"], 2))
bad("critical_threshold_outside", setp(["tasks", 2, "joints", 0, "threshold"], [-2.0, 2.8]))
bad("critical_limit_order", setp(["tasks", 2, "joints", 0, "limit"], [1, -1]))
bad("critical_limit_size", setp(["tasks", 2, "joints", 0, "limit"], [1]))
bad("critical_duplicate", lambda s: s["tasks"][2]["joints"].append(copy.deepcopy(s["tasks"][2]["joints"][0])))
bad("objective_arm_index", lambda s: s["tasks"].append({"type": "manipulability", "priority": 4, "arms": [0, 3]}))
bad("q_opt_size", lambda s: s["tasks"].append({"type": "fault_tolerance", "priority": 4, "q_opt": [[0, 1], []]}))
bad("controller_solver", setp(["controller"], {"solver": "magic"}))
bad("controller_damping", setp(["controller"], {"damping": -0.1}))
bad("controller_bool", setp(["controller"], {"supervisor": "yes"}))
bad("fault_joint", setp(["faults", 0, "joint"], 3))
bad("fault_arm", setp(["faults", 0, "arm"], -1))
bad("fault_reduction", setp(["faults", 0, "reduction"], 1.5))
bad("fault_time", setp(["faults", 0, "time"], -1))
bad("dt_zero", setp(["sim", "dt"], 0))
bad("duration_negative", setp(["sim", "duration"], -3))
bad("dt_longer_than_duration", setp(["sim"], {"dt": 2, "duration": 1}))
bad("too_many_steps", setp(["sim"], {"dt": 1e-6, "duration": 100}))
bad("expectation_order", setp(["expectations"], {"max_joint_speed": {"min": 2, "max": 1}}))
bad("expectation_empty", setp(["expectations"], {"max_joint_speed": {}}))
bad("schema_version", setp(["schema"], "dualarm-lab/scene/9"))
bad("integer_overflow", setp(["faults", 0, "joint"], 2**40))

# Not JSON, or not the right JSON.
good = json.dumps(base(), indent=2)
with open("truncated.json", "w") as f:
    f.write(good[: len(good) // 2])
with open("nan_literal.json", "w") as f:
    f.write(good.replace('"gain": 10', '"gain": NaN'))
with open("infinity_literal.json", "w") as f:
    f.write(good.replace('"gain": 10', '"gain": Infinity'))
with open("negative_infinity_literal.json", "w") as f:
    f.write(good.replace('"gain": 10', '"gain": -Infinity'))
with open("number_overflow.json", "w") as f:
    f.write(good.replace('"gain": 10', '"gain": 1e999'))
# Brackets nested one level past the readers' bound (kMaxNestingDepth = 200), in a note.
with open("nested_too_deep.json", "w") as f:
    f.write(good.replace('"name": "bad_fixture"', '"name": "bad_fixture", "notes": ' + "[" * 201 + "]" * 201, 1))
with open("not_json.json", "w") as f:
    f.write("name: bad_fixture\narms:\n  - robot: planar\n")
with open("top_level_array.json", "w") as f:
    f.write("[" + good + "]\n")
with open("empty.json", "w") as f:
    pass
