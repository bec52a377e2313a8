#!/usr/bin/env python3
"""Writes urdf/clopema.urdf: the clothbench dual-arm cell modelled on CloPeMa (thesis 2.1.2).

Run from anywhere: `python3 urdf/make_clopema_urdf.py` rewrites the URDF next to this script
(`--output PATH` writes it elsewhere; tests/robot checks that the committed file is current).
Only the Python standard library is used. docs/robot.md explains every number; in short:

- Two Yaskawa Motoman MA1400 arms, standard DH (docs/robot.md):
  a = {150, 614, 200, 0, 30, 0} mm, d = {450, 0, 0, -640, 0, 200} mm,
  alpha = {-pi/2, pi, -pi/2, pi/2, pi/2, 0}. DH step i is Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)
  with theta_i = sign_i * q_i + offset_i; offsets {0, -pi/2, 0, 0, 0, 0} make q = 0 the Yaskawa
  zero (upper arm vertical, forearm horizontal), sign_B = -1 makes B > 0 bend the tool down
  (the B range -45/+180 deg then contains the gripper-down wrist). d6 = 200 mm ends at the
  gripper's mounting face (flange plus adapter); our gripper adds its own 70 mm body and 50 mm
  fingers, so tool0 (between the fingertips) is 120 mm beyond the DH frame 6.
- URDF link i's frame is DH frame i-1 rotated by the joint: joint i's <origin> is the fixed part
  of DH step i-1, Tz(d) Tx(a) Rx(alpha), followed by Rz(offset_i), and its axis is sign_i * z.
- Bases on pedestals beside the table on the robot's side (robot faces +y, its left is -x):
  arm base plates at (-+0.40, -0.85, -0.10) m, base x axis = world +y.
- A head frame at the overhead camera pose (1 m above the table centre, OpenCV camera axes:
  x = world +x, y = world -y, z = world -z), as cell/camera_model.h's DefaultOverhead.
"""
import argparse
import math
import os

PI = math.pi
DH_A = [0.150, 0.614, 0.200, 0.0, 0.030, 0.0]       # [m] docs/robot.md
DH_D = [0.450, 0.0, 0.0, -0.640, 0.0, 0.200]        # [m]
DH_ALPHA = [-PI / 2, PI, -PI / 2, PI / 2, PI / 2, 0.0]
OFFSET = [0.0, -PI / 2, 0.0, 0.0, 0.0, 0.0]         # q = 0 is the Yaskawa zero pose
SIGN = [1, 1, 1, 1, -1, 1]                          # B > 0 bends the tool down
NAMES = ["s", "l", "u", "r", "b", "t"]
# Limits [deg] and max speeds [deg/s] (MA1400 data sheet, docs/robot.md).
LOWER = [-170, -90, -83, -150, -45, -200]
UPPER = [170, 155, 92, 150, 180, 200]
SPEED = [220, 200, 220, 185, 164, 610]
# Efforts [N m]: R, B, T are the data sheet's allowable wrist moments (8.8, 8.8, 2.9 N m);
# S, L, U are plausible values for a 4 kg arm (not published), used by nothing but the URDF.
EFFORT = [150, 150, 80, 8.8, 8.8, 2.9]

BASE_XY = {"left": (-0.40, -0.85), "right": (0.40, -0.85)}  # [m] world
BASE_Z = -0.10        # [m] base plate 10 cm below the table top (shoulder 0.35 m above it)
FLOOR_Z = -0.75       # [m] a 75 cm table

GRIPPER_BODY = (0.09, 0.06, 0.07)   # [m] x (closing direction), y, z (approach) of the body
FINGER = (0.008, 0.02, 0.05)        # [m] thickness (x), width (y), length (z): GripperGeometry
MAX_OPENING = 0.05                  # [m] thesis 6.5.2
TOOL_Z = GRIPPER_BODY[2] + FINGER[2]  # tool0 beyond the DH frame 6 (mounting face)


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def rot_x(t):
    c, s = math.cos(t), math.sin(t)
    return [[1, 0, 0], [0, c, -s], [0, s, c]]


def rot_y(t):
    c, s = math.cos(t), math.sin(t)
    return [[c, 0, s], [0, 1, 0], [-s, 0, c]]


def rot_z(t):
    c, s = math.cos(t), math.sin(t)
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def rpy(r):
    """URDF rpy of R = Rz(yaw) Ry(pitch) Rx(roll)."""
    pitch = math.atan2(-r[2][0], math.hypot(r[0][0], r[1][0]))
    if math.hypot(r[0][0], r[1][0]) < 1e-9:
        # gimbal lock (pitch = +-pi/2): only roll - yaw is defined; take yaw = 0
        roll, yaw = math.atan2(-r[1][2], r[1][1]), 0.0
    else:
        roll = math.atan2(r[2][1], r[2][2])
        yaw = math.atan2(r[1][0], r[0][0])
    back = matmul(rot_z(yaw), matmul(rot_y(pitch), rot_x(roll)))
    assert max(abs(back[i][j] - r[i][j]) for i in range(3) for j in range(3)) < 1e-12
    return (roll, pitch, yaw)


def num(x):
    s = "%.9f" % x
    s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def origin(xyz, rot=(0, 0, 0)):
    return '<origin xyz="%s" rpy="%s"/>' % (" ".join(num(v) for v in xyz),
                                             " ".join(num(v) for v in rot))


def box(size):
    return '<box size="%s"/>' % " ".join(num(v) for v in size)


def cyl(radius, length):
    return '<cylinder radius="%s" length="%s"/>' % (num(radius), num(length))


def link(name, shapes, material=None):
    """shapes: list of (geometry xml, xyz, rpy); each is both visual and collision."""
    out = ['  <link name="%s">' % name]
    for geom, xyz, r in shapes:
        mat = '<material name="%s"/>' % material if material else ""
        out.append("    <visual>%s<geometry>%s</geometry>%s</visual>" % (origin(xyz, r), geom, mat))
    for geom, xyz, r in shapes:
        out.append("    <collision>%s<geometry>%s</geometry></collision>" % (origin(xyz, r), geom))
    out.append("  </link>")
    return "\n".join(out)


def fixed(name, parent, child, xyz, r=(0, 0, 0)):
    return ('  <joint name="%s" type="fixed"><parent link="%s"/><child link="%s"/>%s</joint>'
            % (name, parent, child, origin(xyz, r)))


# Link geometry in each URDF link frame (= DH frame i-1 after the joint's rotation; the link
# spans Tz(d_i) then Tx(a_i) from there). Cylinders lie along their local z (URDF).
Y_AXIS = (PI / 2, 0, 0)  # a cylinder along the frame's y
LINK_SHAPES = {
    "s": [(cyl(0.12, 0.26), (0, 0, 0.25), (0, 0, 0)),          # turning base up to the shoulder
          (cyl(0.11, 0.22), (0.15, 0, 0.45), Y_AXIS)],         # L-axis housing
    "l": [(box((0.70, 0.12, 0.16)), (0.307, 0, 0), (0, 0, 0))],  # upper arm, L to U axis
    "u": [(box((0.30, 0.16, 0.18)), (0.10, 0, 0), (0, 0, 0))],   # elbow, U axis to forearm
    "r": [(cyl(0.07, 0.47), (0, 0, -0.285), (0, 0, 0))],        # forearm along -z to the wrist
    "b": [(cyl(0.065, 0.14), (0, 0, 0), (0, 0, 0))],            # B-axis housing (wrist)
    "t": [(cyl(0.045, 0.14), (0, 0, 0.13), (0, 0, 0))],         # wrist flange up to frame 6
}


def arm(side):
    p = side + "_"
    bx, by = BASE_XY[side]
    out = []
    out.append(fixed(p + "base_mount", "world", p + "base_link", (bx, by, BASE_Z), (0, 0, PI / 2)))
    out.append(link(p + "base_link", [
        (box((0.40, 0.40, BASE_Z - FLOOR_Z)), (0, 0, (FLOOR_Z - BASE_Z) / 2), (0, 0, 0)),  # pedestal
        (cyl(0.15, 0.12), (0, 0, 0.06), (0, 0, 0))], "pedestal"))                        # base
    parent = p + "base_link"
    for i in range(6):
        if i == 0:
            xyz, r = (0, 0, 0), rot_z(OFFSET[0])
        else:
            xyz = (DH_A[i - 1], 0, DH_D[i - 1])
            r = matmul(rot_x(DH_ALPHA[i - 1]), rot_z(OFFSET[i]))
        child = p + "link_" + NAMES[i]
        out.append(link(child, LINK_SHAPES[NAMES[i]], "motoman_blue"))
        lim = '<limit lower="%s" upper="%s" velocity="%s" effort="%s"/>' % (
            num(math.radians(LOWER[i])), num(math.radians(UPPER[i])),
            num(math.radians(SPEED[i])), num(EFFORT[i]))
        out.append('  <joint name="%sjoint_%s" type="revolute"><parent link="%s"/>'
                   '<child link="%s"/>%s<axis xyz="0 0 %d"/>%s</joint>'
                   % (p, NAMES[i], parent, child, origin(xyz, rpy(r)), SIGN[i], lim))
        parent = child
    # DH frame 6 (the gripper's mounting face) and the gripper.
    out.append(fixed(p + "joint_flange", parent, p + "gripper", (DH_A[5], 0, DH_D[5]),
                     rpy(rot_x(DH_ALPHA[5]))))
    out.append(link(p + "gripper", [(box(GRIPPER_BODY), (0, 0, GRIPPER_BODY[2] / 2), (0, 0, 0))],
                    "gripper_grey"))
    # Fingers: each joint value is half the opening (inner face at +-q along tool0 x); the
    # finger frames sit in the tip plane, the boxes reach back along -z.
    for k, sx in ((1, 1), (2, -1)):
        name = "%sfinger_%d" % (p, k)
        out.append(link(name, [(box(FINGER), (sx * FINGER[0] / 2, 0, -FINGER[2] / 2), (0, 0, 0))],
                        "finger_black"))
        mimic = '<mimic joint="%sfinger_joint_1"/>' % p if k == 2 else ""
        out.append('  <joint name="%sfinger_joint_%d" type="prismatic"><parent link="%sgripper"/>'
                   '<child link="%s"/>%s<axis xyz="%d 0 0"/>'
                   '<limit lower="0" upper="%s" velocity="0.1" effort="50"/>%s</joint>'
                   % (p, k, p, name, origin((0, 0, TOOL_Z)), sx, num(MAX_OPENING / 2), mimic))
    out.append('  <link name="%stool0"/>' % p)
    out.append(fixed(p + "joint_tool0", p + "gripper", p + "tool0", (0, 0, TOOL_Z)))
    return "\n".join(out)


def main():
    parts = ['<?xml version="1.0"?>',
             "<!-- Generated by urdf/make_clopema_urdf.py (edit that, not this); docs/robot.md. -->",
             '<robot name="clopema">',
             '  <material name="motoman_blue"><color rgba="0.1 0.3 0.7 1"/></material>',
             '  <material name="pedestal"><color rgba="0.4 0.4 0.4 1"/></material>',
             '  <material name="gripper_grey"><color rgba="0.6 0.6 0.6 1"/></material>',
             '  <material name="finger_black"><color rgba="0.1 0.1 0.1 1"/></material>',
             '  <material name="head_grey"><color rgba="0.3 0.3 0.3 1"/></material>',
             '  <link name="world"/>']
    parts.append(arm("left"))
    parts.append(arm("right"))
    # The stereo head: the camera frame 1 m above the table centre looking down; its housing
    # sits above the camera (out of view), on a mast behind the robot.
    parts.append(fixed("head_mount", "world", "head", (0, 0, 1.0), (PI, 0, 0)))
    parts.append(link("head", [(box((0.30, 0.10, 0.08)), (0, 0, -0.06), (0, 0, 0))], "head_grey"))
    parts.append(fixed("head_mast_mount", "world", "head_mast", (0, -1.15, 0)))
    parts.append(link("head_mast", [
        (cyl(0.05, 1.2 - FLOOR_Z), (0, 0, (1.2 + FLOOR_Z) / 2), (0, 0, 0)),
        (box((0.06, 1.15, 0.06)), (0, 1.15 / 2, 1.15), (0, 0, 0))], "head_grey"))
    parts.append("</robot>")
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", default=os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "clopema.urdf"))
    path = parser.parse_args().output
    with open(path, "w") as f:
        f.write("\n".join(parts) + "\n")


if __name__ == "__main__":
    main()
