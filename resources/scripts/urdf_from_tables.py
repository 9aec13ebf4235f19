#!/usr/bin/env python3
"""Writes the URDFs under resources/robots/ from kinematic tables.

Baxter, LWR4+ and JACO2 come from the robot model files beside them (the same DH rows,
limits and joint names, so the URDF and the JSON give the same chain); the UR5e and the
Franka Panda from their makers' published tables, written out below with their sources.

    python3 resources/scripts/urdf_from_tables.py      # rewrites resources/robots/*.urdf

Each DH row i (standard: Rz(theta) Tz(d) Tx(a) Rx(alpha), theta = sign q + offset) becomes
joint i about its z axis (axis -z for sign -1); the fixed part of row i, Rz(offset) Tz(d)
Tx(a) Rx(alpha), is the origin of joint i+1 (or of the fixed flange joint). Modified DH
rows (Craig: Rx(alpha) Tx(a) Rz(theta) Tz(d)) put Rx(alpha) Tx(a) Tz(d) in joint i's origin.
"""
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
ROBOTS = os.path.normpath(os.path.join(HERE, "..", "robots"))


def matmul(A, B):
    return [[sum(A[r][k] * B[k][c] for k in range(4)) for c in range(4)] for r in range(4)]


def rz(t):
    c, s = math.cos(t), math.sin(t)
    return [[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]


def rx(t):
    c, s = math.cos(t), math.sin(t)
    return [[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]]


def trans(x, y, z):
    return [[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]]


def rpy_matrix(r, p, y):
    # URDF: R = Rz(yaw) Ry(pitch) Rx(roll)
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr, 0],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr, 0],
            [-sp, cp * sr, cp * cr, 0], [0, 0, 0, 1]]


def frame(xyz, rpy):
    T = rpy_matrix(*rpy)
    for i in range(3):
        T[i][3] = xyz[i]
    return T


def to_rpy(T):
    pitch = math.asin(max(-1.0, min(1.0, -T[2][0])))
    if abs(math.cos(pitch)) > 1e-12:
        roll = math.atan2(T[2][1], T[2][2])
        yaw = math.atan2(T[1][0], T[0][0])
    else:
        roll, yaw = 0.0, math.atan2(-T[0][1], T[1][1])
    return roll, pitch, yaw


def num(x):
    return "0" if abs(x) < 1e-15 else repr(float(x))


def origin(T):
    r, p, y = to_rpy(T)
    return '<origin xyz="%s %s %s" rpy="%s %s %s"/>' % (num(T[0][3]), num(T[1][3]), num(T[2][3]), num(r), num(p), num(y))


def link_xml(name, colour, seg=None, radius=0.04, box=None):
    """A link with a cylinder from its origin to the next joint (seg = that point)."""
    out = ['  <link name="%s">' % name]
    if box:
        out.append('    <visual><origin xyz="0 0 %s"/><geometry><box size="%s %s %s"/></geometry>'
                   '<material name="%s_c"><color rgba="%s 1"/></material></visual>'
                   % (num(box[2] / 2), num(box[0]), num(box[1]), num(box[2]), name, colour))
    if seg is not None:
        L = math.sqrt(sum(c * c for c in seg))
        if L > 1e-9:
            # cylinder z onto seg: rotate about y by atan2(hypot(x,y), z), then about z
            pitch = math.atan2(math.hypot(seg[0], seg[1]), seg[2])
            yaw = math.atan2(seg[1], seg[0])
            R = matmul(rz(yaw), [[math.cos(pitch), 0, math.sin(pitch), 0], [0, 1, 0, 0],
                                 [-math.sin(pitch), 0, math.cos(pitch), 0], [0, 0, 0, 1]])
            for i in range(3):
                R[i][3] = seg[i] / 2
            out.append('    <visual>%s<geometry><cylinder radius="%s" length="%s"/></geometry>'
                       '<material name="%s_c"><color rgba="%s 1"/></material></visual>'
                       % (origin(R), num(radius), num(L), name, colour))
        out.append('    <visual><geometry><sphere radius="%s"/></geometry>'
                   '<material name="%s_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>'
                   % (num(1.25 * radius), name))
    out.append('  </link>')
    return "\n".join(out)


def chain_xml(prefix_link, mount, rows, tool, flange, tool_link, colour, radius, modified=False):
    """rows: dicts name, a, alpha, d, offset, sign, lower, upper, velocity, continuous, link."""
    out = []
    origins = []
    # origin of joint i (in the previous link's frame) and the flange origin
    if modified:
        origins = [matmul(matmul(rx(r["alpha"]), trans(r["a"], 0, 0)), trans(0, 0, r["d"])) for r in rows]
        origins[0] = matmul(mount, origins[0])
        flange_origin = tool  # modified tables list the flange row separately
        tool = None
    else:
        prev = mount
        for r in rows:
            origins.append(prev)
            prev = matmul(matmul(matmul(rz(r["offset"]), trans(0, 0, r["d"])), trans(r["a"], 0, 0)), rx(r["alpha"]))
        flange_origin = prev
    parent = prefix_link
    for i, r in enumerate(rows):
        nxt = origins[i + 1] if i + 1 < len(rows) else flange_origin
        out.append(link_xml(r["link"], colour, [nxt[0][3], nxt[1][3], nxt[2][3]], radius))
        axis = "0 0 1" if r["sign"] > 0 else "0 0 -1"
        typ = "continuous" if r["continuous"] else "revolute"
        lim = ('<limit velocity="%s" effort="0"/>' % num(r["velocity"]) if r["continuous"] else
               '<limit lower="%s" upper="%s" velocity="%s" effort="0"/>'
               % (num(r["lower"]), num(r["upper"]), num(r["velocity"])))
        out.append('  <joint name="%s" type="%s">\n    <parent link="%s"/><child link="%s"/>\n    %s\n'
                   '    <axis xyz="%s"/>\n    %s\n  </joint>' % (r["name"], typ, parent, r["link"], origin(origins[i]), axis, lim))
        parent = r["link"]
    out.append('  <link name="%s"/>' % flange)
    out.append('  <joint name="%s_fixed" type="fixed">\n    <parent link="%s"/><child link="%s"/>\n    %s\n  </joint>'
               % (flange, parent, flange, origin(flange_origin)))
    if tool is not None and tool_link:
        out.append('  <link name="%s"/>' % tool_link)
        out.append('  <joint name="%s_fixed" type="fixed">\n    <parent link="%s"/><child link="%s"/>\n    %s\n  </joint>'
                   % (tool_link, flange, tool_link, origin(tool)))
    return "\n".join(out)


def rows_from_json(path, link_of):
    j = json.load(open(path))
    rows = []
    for x in j["joints"]:
        dh = x["dh"]
        rows.append(dict(name=x["name"], a=dh.get("a", 0), alpha=dh.get("alpha", 0), d=dh.get("d", 0),
                         offset=dh.get("theta_offset", 0), sign=dh.get("sign", 1), lower=x.get("lower"),
                         upper=x.get("upper"), velocity=x["velocity"], continuous=x.get("continuous", False),
                         link=link_of(x["name"])))

    def fr(f):
        if "rotation" in f:
            r = f["rotation"]
            T = [[r[0], r[1], r[2], 0], [r[3], r[4], r[5], 0], [r[6], r[7], r[8], 0], [0, 0, 0, 1]]
        else:
            T = rpy_matrix(*f.get("rpy", [0, 0, 0]))
        for i, v in enumerate(f.get("xyz", [0, 0, 0])):
            T[i][3] = v
        return T
    return j, rows, fr(j.get("mount", {})), fr(j.get("tool", {}))


def header(title, source):
    return ('<?xml version="1.0"?>\n<!-- %s\n     Written by resources/scripts/urdf_from_tables.py; %s -->\n' % (title, source))


def write(name, text):
    with open(os.path.join(ROBOTS, name), "w") as f:
        f.write(text)


def main():
    # LWR4+ and JACO2: one arm each, base link = the model's base frame.
    for stem, base, flange, colour, radius in [("lwr4plus", "lwr_base_link", "lwr_flange", "0.95 0.55 0.15", 0.055),
                                               ("jaco2", "j2n6s300_link_base", "j2n6s300_end_effector", "0.2 0.2 0.22", 0.04)]:
        j, rows, mount, tool = rows_from_json(os.path.join(ROBOTS, stem + ".json"),
                                              lambda n: n.replace("_joint", "_link"))
        body = chain_xml(base, mount, rows, tool, flange, None, colour, radius)
        write(stem + ".urdf", header(j["name"], "same DH rows, limits and joint names as %s.json (%s)" % (stem, j["source"]))
              + '<robot name="%s">\n%s\n%s\n</robot>\n' % (stem, link_xml(base, colour, None, radius, box=(0.16, 0.16, 0.02)), body))

    # Baxter: both arms on the torso, each through its arm mount (hardware.md), as baxter.urdf does.
    parts = [link_xml("torso", "0.55 0.1 0.1", None, 0.05, box=(0.3, 0.4, 0.05))]
    for side, sgn in [("left", 1), ("right", -1)]:
        j, rows, mount, tool = rows_from_json(os.path.join(ROBOTS, "baxter_%s.json" % side), lambda n: n)
        arm_mount = frame([0.024645, sgn * 0.219645, 0.118588], [0, 0, sgn * 0.7854])
        parts.append('  <link name="%s_arm_mount"/>' % side)
        parts.append('  <joint name="%s_torso_arm_mount" type="fixed">\n    <parent link="torso"/><child link="%s_arm_mount"/>\n    %s\n  </joint>'
                     % (side, side, origin(arm_mount)))
        parts.append(chain_xml("%s_arm_mount" % side, trans(0.055695, 0, 0.011038), rows, tool, "%s_hand" % side,
                               "%s_gripper" % side, "0.6 0.12 0.12", 0.05))
    write("baxter.urdf", header("Rethink Baxter, torso and both arms",
                                "same DH rows, limits and joint names as baxter_left.json and baxter_right.json; "
                                "arm mounts from baxter_description/urdf/baxter.urdf (baxter_common 1.2.0); "
                                "chains: torso -> left_gripper, torso -> right_gripper")
          + '<robot name="baxter">\n%s\n</robot>\n' % "\n".join(parts))

    # UR5e: Universal Robots' published standard DH table ("DH parameters for calculations
    # of kinematics and dynamics", universal-robots.com, UR5e row); limits from the UR5e
    # datasheet: every joint +-360 deg, 180 deg/s.
    pi = math.pi
    ur = [("shoulder_pan", 0, pi / 2, 0.1625), ("shoulder_lift", -0.425, 0, 0), ("elbow", -0.3922, 0, 0),
          ("wrist_1", 0, pi / 2, 0.1333), ("wrist_2", 0, -pi / 2, 0.0997), ("wrist_3", 0, 0, 0.0996)]
    links = ["shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link", "wrist_2_link", "wrist_3_link"]
    rows = [dict(name=n + "_joint", a=a, alpha=al, d=d, offset=0, sign=1, lower=-2 * pi, upper=2 * pi,
                 velocity=pi, continuous=False, link=links[i]) for i, (n, a, al, d) in enumerate(ur)]
    ident = trans(0, 0, 0)
    write("ur5e.urdf", header("Universal Robots UR5e (6 DOF)",
                              "standard DH from Universal Robots' article 'DH parameters for calculations of kinematics "
                              "and dynamics' (UR5e: d1 0.1625, a2 -0.425, a3 -0.3922, d4 0.1333, d5 0.0997, d6 0.0996, "
                              "alpha1 = alpha4 = pi/2, alpha5 = -pi/2); limits: UR5e datasheet, working range +-360 deg "
                              "and 180 deg/s on every joint (ur_description narrows the elbow to +-180 deg)")
          + '<robot name="ur5e">\n%s\n%s\n</robot>\n' % (link_xml("base_link", "0.35 0.55 0.75", None, 0.045, box=(0.15, 0.15, 0.02)),
                                                         chain_xml("base_link", ident, rows, ident, "tool0", None, "0.35 0.55 0.75", 0.045)))

    # Franka Emika Panda: Franka's published modified (Craig) DH table and limits
    # (frankaemika.github.io/docs/control_parameters.html, "Denavit-Hartenberg parameters"
    # and "Limits for Panda"): flange d = 0.107 after joint 7.
    fr_rows = [(0, 0, 0.333), (0, -pi / 2, 0), (0, pi / 2, 0.316), (0.0825, pi / 2, 0),
               (-0.0825, -pi / 2, 0.384), (0, pi / 2, 0), (0.088, pi / 2, 0)]
    qmax = [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]
    qmin = [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]
    dqmax = [2.1750, 2.1750, 2.1750, 2.1750, 2.6100, 2.6100, 2.6100]
    rows = [dict(name="panda_joint%d" % (i + 1), a=a, alpha=al, d=d, offset=0, sign=1, lower=qmin[i], upper=qmax[i],
                 velocity=dqmax[i], continuous=False, link="panda_link%d" % (i + 1)) for i, (a, al, d) in enumerate(fr_rows)]
    write("panda.urdf", header("Franka Emika Panda (7 DOF)",
                               "modified DH, joint limits and velocity limits as Franka publishes them "
                               "(frankaemika.github.io/docs/control_parameters.html); flange 0.107 along joint 7's axis")
          + '<robot name="panda">\n%s\n%s\n</robot>\n' % (link_xml("panda_link0", "0.92 0.92 0.92", None, 0.05, box=(0.2, 0.2, 0.02)),
                                                          chain_xml("panda_link0", ident, rows, trans(0, 0, 0.107), "panda_link8",
                                                                    None, "0.92 0.92 0.92", 0.05, modified=True)))


if __name__ == "__main__":
    main()
