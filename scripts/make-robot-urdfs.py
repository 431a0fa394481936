#!/usr/bin/env python3
"""Writes the URDF files of share/robots/ from published kinematic tables.

The numbers (DH tables, link lengths, joint limits) are the manufacturers'
published data, cited in each file; the files are written here, not copied.
Two styles, so that the reader and the DHHM conversion see both:
  - "dh": link i is DH frame i-1 turned by joint i (classic DH tables:
    UR, ABB IRB 120, the SCARA);
  - "craig": modified (Craig) DH, T = Rx(alpha) Tx(a) Rz(theta) Tz(d) (Franka);
  - "upright": every link frame parallel to the base at the zero pose, the
    joint axes +-z / +-y (KUKA LBR iiwa).
Run from the repository root: python3 scripts/make-robot-urdfs.py
"""
import math

PI = math.pi


class M4:
    """A 4x4 homogeneous transform (row-major lists); `a @ b` is the product."""

    def __init__(self, rows):
        self.rows = rows

    def __matmul__(self, other):
        return M4([[sum(self.rows[i][k] * other.rows[k][j] for k in range(4)) for j in range(4)]
                   for i in range(4)])


def eye():
    return M4([[1.0 if i == j else 0.0 for j in range(4)] for i in range(4)])


def rx(a):
    c, s = math.cos(a), math.sin(a)
    return M4([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def rz(a):
    c, s = math.cos(a), math.sin(a)
    return M4([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def trans(x, y, z):
    return M4([[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1.0]])


def num(v):
    v = 0.0 if abs(v) < 1e-15 else v
    text = repr(round(v, 15))
    return text[:-2] if text.endswith(".0") else text


def origin(m):
    r = m.rows  # R = Rz(yaw) Ry(pitch) Rx(roll), URDF's fixed-axis rpy
    pitch = math.asin(max(-1.0, min(1.0, -r[2][0])))
    roll = math.atan2(r[2][1], r[2][2])
    yaw = math.atan2(r[1][0], r[0][0])
    xyz = " ".join(num(r[i][3]) for i in range(3))
    rpy = " ".join(num(v) for v in (roll, pitch, yaw))
    return f'<origin xyz="{xyz}" rpy="{rpy}"/>'


def write(path, name, comment, links, joints):
    lines = ['<?xml version="1.0"?>', "<!--"] + ["  " + c for c in comment] + ["-->", f'<robot name="{name}">']
    lines += [f'  <link name="{l}"/>' for l in links]
    for j in joints:
        lines.append(f'  <joint name="{j["name"]}" type="{j["type"]}">')
        lines.append(f'    <parent link="{j["parent"]}"/>')
        lines.append(f'    <child link="{j["child"]}"/>')
        lines.append("    " + origin(j["origin"]))
        if j["type"] != "fixed":
            lines.append('    <axis xyz="%s"/>' % " ".join(num(v) for v in j.get("axis", (0, 0, 1))))
        if j["type"] in ("revolute", "prismatic"):
            lo, hi = j["limits"]
            lines.append(f'    <limit lower="{num(lo)}" upper="{num(hi)}" effort="{num(j["effort"])}" '
                         f'velocity="{num(j["velocity"])}"/>')
        lines.append("  </joint>")
    lines.append("</robot>")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def dh_robot(path, name, comment, link_names, table, tip, limits, effort, velocity, types=None):
    """table rows (theta~, d~, a~, alpha~) of classic DH; T = Rz(q + theta) Tz(d) Tx(a) Rx(alpha)
    (prismatic: Tz(q + d))."""
    n = len(table)
    types = types or ["revolute"] * n
    joints = []
    post = eye()  # static part of the previous joint
    for i, (theta, d, a, alpha) in enumerate(table):
        pre = rz(theta) @ (trans(0, 0, d) if types[i] == "prismatic" else eye())
        joints.append(dict(name=f"joint{i + 1}" if link_names is None else link_names[i + 1][0],
                           type=types[i], parent=link_names[i][1] if link_names else None,
                           child=link_names[i + 1][1], origin=post @ pre, limits=limits[i],
                           effort=effort[i], velocity=velocity[i]))
        post = (trans(0, 0, d) if types[i] == "revolute" else eye()) @ trans(a, 0, 0) @ rx(alpha)
    joints.append(dict(name=tip[0], type="fixed", parent=link_names[n][1], child=tip[1], origin=post))
    write(path, name, comment, [l for _, l in link_names] + [tip[1]], joints)


UR = {  # NOTES.md, the manufacturer's nominal DH: d1, a2, a3, d4, d5, d6
    "ur3e": (0.15185, -0.24355, -0.2132, 0.13105, 0.08535, 0.0921),
    "ur5e": (0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996),
    "ur10e": (0.1807, -0.6127, -0.57155, 0.17415, 0.11985, 0.11655),
    "ur16e": (0.1807, -0.4784, -0.36, 0.17415, 0.11985, 0.11655),
}
UR_LINKS = [("", "base_link"), ("shoulder_pan_joint", "shoulder_link"),
            ("shoulder_lift_joint", "upper_arm_link"), ("elbow_joint", "forearm_link"),
            ("wrist_1_joint", "wrist_1_link"), ("wrist_2_joint", "wrist_2_link"),
            ("wrist_3_joint", "wrist_3_link")]
for model, (d1, a2, a3, d4, d5, d6) in UR.items():
    table = [(0, d1, 0, PI / 2), (0, 0, a2, 0), (0, 0, a3, 0), (0, d4, 0, PI / 2), (0, d5, 0, -PI / 2),
             (0, d6, 0, 0)]
    dh_robot(f"share/robots/{model}.urdf", model,
             [f"Universal Robots {model.upper()[:-1]}e: the manufacturer's nominal DH parameters",
              "(universal-robots.com, 'DH parameters for calculations of kinematics and dynamics';",
              "docs/kinematics.md), the same numbers as robots/" + model + ".json. Limits +-2 pi.",
              "effort [N m] and velocity [rad/s] are placeholders of the class (robocal ignores them).",
              "Written by scripts/make-robot-urdfs.py."],
             UR_LINKS, table, ("flange", "tool0"), [(-2 * PI, 2 * PI)] * 6, [150, 150, 150, 28, 28, 28],
             [PI] * 6)

# ABB IRB 120 (product specification 3HAC035960: 290, 270, 70, 302, 72 mm; axis ranges).
deg = PI / 180
dh_robot("share/robots/abb_irb120.urdf", "abb_irb120",
         ["ABB IRB 120, classic DH from the product specification's dimensions (3HAC035960-001):",
          "base to axis 2: 290 mm, axis 2 to 3: 270 mm, axis 3 to 4 offset: 70 mm, axis 3 to wrist: 302 mm,",
          "wrist to flange: 72 mm; axis ranges +-165, +-110, -110..+70, +-160, +-120, +-400 deg.",
          "Zero pose: upper arm vertical, forearm horizontal. The senses of axes 2 and 3 are those",
          "of the DH frames; compare with the controller's before using its readings.",
          "effort [N m] is a placeholder; velocity [rad/s] from the specification (250, 250, 250, 320, 320, 420 deg/s).",
          "Written by scripts/make-robot-urdfs.py."],
         [("", "base_link"), ("joint_1", "link_1"), ("joint_2", "link_2"), ("joint_3", "link_3"),
          ("joint_4", "link_4"), ("joint_5", "link_5"), ("joint_6", "link_6")],
         [(0, 0.290, 0, -PI / 2), (-PI / 2, 0, 0.270, 0), (0, 0, 0.070, -PI / 2), (0, 0.302, 0, PI / 2),
          (0, 0, 0, -PI / 2), (0, 0.072, 0, 0)],
         ("joint_6-tool0", "tool0"),
         [(-165 * deg, 165 * deg), (-110 * deg, 110 * deg), (-110 * deg, 70 * deg), (-160 * deg, 160 * deg),
          (-120 * deg, 120 * deg), (-400 * deg, 400 * deg)],
         [10] * 6, [v * deg for v in (250, 250, 250, 320, 320, 420)])

# A 4-axis SCARA (RRPR), all axes vertical.
dh_robot("share/robots/scara_rrpr.urdf", "scara_rrpr",
         ["A generic 4-axis SCARA (RRPR) with the geometry of the 600 mm class (e.g. Epson LS6-602:",
          "arm 1 325 mm, arm 2 275 mm, 200 mm stroke); not a specific product's calibration data.",
          "Axis 1 and 2 vertical (up), the quill (axis 3, prismatic) and axis 4 point down",
          "(alpha2 = 180 deg); axis 1 at 0.2 m above the base. All axes are parallel: the",
          "parameter selection of docs/kinematics.md decides by identifiability.",
          "Limits: +-132 deg, +-141 deg, 0..0.2 m, +-360 deg; effort and velocity placeholders.",
          "Written by scripts/make-robot-urdfs.py."],
         [("", "base_link"), ("joint_1", "arm_1"), ("joint_2", "arm_2"), ("joint_3", "quill"),
          ("joint_4", "quill_rotation")],
         [(0, 0.2, 0.325, 0), (0, 0, 0.275, PI), (0, 0, 0, 0), (0, 0, 0, 0)],
         ("flange_joint", "flange"),
         [(-132 * deg, 132 * deg), (-141 * deg, 141 * deg), (0, 0.2), (-2 * PI, 2 * PI)],
         [10, 10, 100, 2], [PI, PI, 1.0, 2 * PI], types=["revolute", "revolute", "prismatic", "revolute"])

# Franka Emika Panda: the modified (Craig) DH table of Franka's documentation
# (frankaemika.github.io/docs/control_parameters.html): rows (a, d, alpha).
panda = [(0, 0.333, 0), (0, 0, -PI / 2), (0, 0.316, PI / 2), (0.0825, 0, PI / 2), (-0.0825, 0.384, -PI / 2),
         (0, 0, PI / 2), (0.088, 0, PI / 2)]
panda_min = [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]
panda_max = [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]
panda_effort = [87, 87, 87, 87, 12, 12, 12]
panda_velocity = [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]
joints = []
for i, (a, d, alpha) in enumerate(panda):
    joints.append(dict(name=f"panda_joint{i + 1}", type="revolute", parent=f"panda_link{i}", child=f"panda_link{i + 1}",
                       origin=rx(alpha) @ trans(a, 0, 0) @ trans(0, 0, d), limits=(panda_min[i], panda_max[i]),
                       effort=panda_effort[i], velocity=panda_velocity[i]))
joints.append(dict(name="panda_joint8", type="fixed", parent="panda_link7", child="panda_link8",
                   origin=trans(0, 0, 0.107)))
write("share/robots/franka_panda.urdf", "franka_panda",
      ["Franka Emika Panda: the modified (Craig) DH parameters, joint limits, torques and speeds of",
       "Franka's documentation (frankaemika.github.io/docs/control_parameters.html):",
       "T_{i-1}_i = Rx(alpha) Tx(a) Rz(q) Tz(d); panda_link8 is the flange (d = 0.107 m).",
       "Written by scripts/make-robot-urdfs.py."],
      [f"panda_link{i}" for i in range(9)], joints)

# KUKA LBR iiwa 14 R820: base to axis 2 360 mm, axis 2 to 4 420 mm, axis 4 to 6 400 mm,
# axis 6 to flange 126 mm; ranges +-170, +-120, +-170, +-120, +-170, +-120, +-175 deg.
iiwa_axes = [(0, 0, 1), (0, 1, 0), (0, 0, 1), (0, -1, 0), (0, 0, 1), (0, 1, 0), (0, 0, 1)]
iiwa_steps = [0.15, 0.21, 0.21, 0.21, 0.20, 0.20, 0.063]  # joint origins along z; totals 0.36, 0.42, 0.40
iiwa_range = [170, 120, 170, 120, 170, 120, 175]
iiwa_effort = [320, 320, 176, 176, 110, 40, 40]
iiwa_velocity = [85, 85, 100, 75, 130, 135, 135]
joints = []
for i in range(7):
    joints.append(dict(name=f"iiwa_joint_{i + 1}", type="revolute", parent=f"iiwa_link_{i}", child=f"iiwa_link_{i + 1}",
                       origin=trans(0, 0, iiwa_steps[i]), axis=iiwa_axes[i],
                       limits=(-iiwa_range[i] * deg, iiwa_range[i] * deg), effort=iiwa_effort[i],
                       velocity=iiwa_velocity[i] * deg))
joints.append(dict(name="iiwa_joint_ee", type="fixed", parent="iiwa_link_7", child="iiwa_link_ee",
                   origin=trans(0, 0, 0.063)))
write("share/robots/kuka_iiwa14.urdf", "kuka_iiwa14",
      ["KUKA LBR iiwa 14 R820 from its specification: base to axis 2 360 mm, axis 2 to 4 420 mm,",
       "axis 4 to 6 400 mm, axis 6 to the flange 126 mm; axis ranges +-170, +-120, +-170, +-120,",
       "+-170, +-120, +-175 deg; torques 320, 320, 176, 176, 110, 40, 40 N m; speeds 85, 85, 100, 75,",
       "130, 135, 135 deg/s. At the zero pose the arm stands upright and every link frame is",
       "parallel to the base; axes 2 and 6 turn about +y, axis 4 about -y (check the senses",
       "against the controller). iiwa_link_ee is the flange. Written by scripts/make-robot-urdfs.py."],
      [f"iiwa_link_{i}" for i in range(8)] + ["iiwa_link_ee"], joints)
