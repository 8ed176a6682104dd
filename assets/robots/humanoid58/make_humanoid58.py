#!/usr/bin/env python3
"""Generator and checker for the Rehearse humanoid58 robot description.

    python3 make_humanoid58.py          rewrites humanoid58.urdf, markers.yaml and README.md
    python3 make_humanoid58.py --check  re-reads humanoid58.urdf and markers.yaml and checks them

All dimensions live in this file so that the URDF, the markers and the README stay
consistent. Output is deterministic (no time stamps, no randomness): running the generator
twice gives identical files. Standard library only.

The check reads the written URDF (not the generator's tables), so it also catches a file
edited by hand. It recomputes the joint count and conventions, the mass properties, the
standing height, the centre of mass at q = 0, and the clearance between collision shapes at
q = 0 and at a moderate pose (arms raised forward 90 degrees, elbows bent 90 degrees).
Shape distances are exact for the convex primitives (box, cylinder, sphere): closest points
come from alternating projections, and the reported clearance is a certified lower bound
(the gap between the two shapes' support planes along the found direction).
"""

import argparse
import math
import os
import sys
import textwrap
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
URDF_PATH = os.path.join(HERE, "humanoid58.urdf")
MARKERS_PATH = os.path.join(HERE, "markers.yaml")
README_PATH = os.path.join(HERE, "README.md")
ROBOT_NAME = "humanoid58"
HALF_PI = math.pi / 2.0

# --------------------------------------------------------------------------------------------
# Dimensions (metres). World at q = 0: z up, x forward, y left; every link frame is parallel
# to the pelvis frame at q = 0, so every joint origin below is a pure translation.
# --------------------------------------------------------------------------------------------

PELVIS_Z = 0.93  # pelvis origin above the soles when standing straight
PELVIS_BOX = (0.22, 0.26, 0.16)  # depth x, width y, height z; centred on the pelvis origin

# Legs. The hip joints sit 4 cm behind the pelvis centre so that the upper body's mass lies
# forward of the ankles (the centre of mass then projects near the middle of the feet).
HIP_X = -0.04
HIP_Y = 0.09
HIP_ROLL_DZ = -0.04  # pelvis -> hip roll
HIP_YAW_DZ = -0.03  # hip roll -> hip yaw
HIP_PITCH_DZ = -0.03  # hip yaw -> hip pitch (thigh frame)
THIGH_LEN = 0.38  # hip pitch -> knee
SHANK_LEN = 0.37  # knee -> ankle
ANKLE_Z = 0.08  # ankle axes above the sole
THIGH_R = 0.065
SHANK_R = 0.055
FOOT_BOX = (0.22, 0.10, 0.04)  # sole: length x, width y, thickness z
FOOT_X = 0.04  # sole centre ahead of the ankle: heel 7 cm behind, toe 15 cm ahead

# Waist, torso, head.
WAIST_YAW_DZ = 0.08  # pelvis -> waist yaw
WAIST_PITCH_DZ = 0.04  # waist yaw -> waist pitch (= waist roll = torso frame)
TORSO_BOX = (0.20, 0.26, 0.34)
TORSO_BOX_Z = 0.20  # torso box centre above the torso frame
TORSO_MASS_X = 0.045  # torso mass centre ahead of the shell centre (battery, computer in front)
NECK_DZ = 0.36  # torso -> head yaw
HEAD_ROLL_DZ = 0.03  # head yaw -> head roll
HEAD_PITCH_DZ = 0.03  # head roll -> head pitch (head frame)
HEAD_R = 0.105
HEAD_CENTRE = (0.01, 0.0, 0.075)  # sphere centre in the head frame

# Arms.
SHOULDER_XYZ = (0.01, 0.17, 0.31)  # torso -> shoulder pitch (left; y mirrored on the right)
SHOULDER_ROLL_DY = 0.045  # shoulder pitch -> shoulder roll: arm line at y = 0.215
SHOULDER_YAW_DZ = -0.06  # shoulder roll -> shoulder yaw (upper arm frame)
UPPER_ARM_DZ = -0.23  # shoulder yaw -> elbow (shoulder-to-elbow 0.29)
FOREARM_YAW_DZ = -0.12  # elbow -> wrist yaw
FOREARM_ROLL_DZ = -0.13  # wrist yaw -> wrist roll (= wrist pitch = palm frame; elbow-to-wrist 0.25)
UPPER_ARM_R = 0.045
FOREARM_R = 0.04

# Hand (palm frame at the wrist; fingers hang down, palm faces the thigh, thumb forward).
PALM_BOX = (0.09, 0.03, 0.09)  # width x, thickness y, length z
PALM_Z = -0.05  # palm box centre below the wrist
KNUCKLE_Z = -0.095  # finger base joints (the palm's lower edge)
FINGER_X = {"index": 0.03375, "middle": 0.01125, "ring": -0.01125, "pinky": -0.03375}
FINGER_PROXIMAL_LEN = {"index": 0.045, "middle": 0.050, "ring": 0.045, "pinky": 0.037}
FINGER_INTERMEDIATE_LEN = {"index": 0.040, "middle": 0.042, "ring": 0.040, "pinky": 0.033}
FINGER_R = {"index": 0.0075, "middle": 0.0075, "ring": 0.0075, "pinky": 0.0065}
INDEX_METACARPAL_DZ = 0.01  # spread pivot this far above the index knuckle
THUMB_YAW_XYZ = (0.036, 0.0, -0.020)  # palm -> thumb yaw axis (front edge, near the wrist)
THUMB_PITCH_XYZ = (0.022, 0.0, -0.008)  # thumb yaw -> thumb proximal pitch (thumb at x 0.058)
THUMB_LEN = (0.037, 0.031, 0.026)  # proximal, intermediate, distal
THUMB_R = (0.0085, 0.008, 0.0075)

# --------------------------------------------------------------------------------------------
# Joint limits: (lower, upper, effort N·m, velocity rad/s). Sides use the same axes (+x/+y/+z)
# on both sides, so limits of roll joints are mirrored; finger axes are mirrored instead so
# that positive is flexion on both hands. Left-side values are given; see mirror().
# --------------------------------------------------------------------------------------------

LIMITS = {
    "hip_roll": (-0.09, 0.79, 230.0, 12.0),  # left: + = abduction (leg out to +y)
    "hip_yaw": (-0.70, 0.70, 120.0, 12.0),
    "hip_pitch": (-1.75, 0.70, 230.0, 9.0),  # - = flexion (leg forward)
    "knee_pitch": (-0.09, 1.92, 230.0, 9.0),  # + = flexion (foot backward)
    "ankle_pitch": (-1.05, 0.52, 80.0, 13.0),  # + = toes down
    "ankle_roll": (-0.44, 0.44, 80.0, 13.0),
    "waist_yaw": (-1.05, 1.05, 100.0, 8.0),
    "waist_pitch": (-0.52, 1.22, 100.0, 8.0),  # + = bend forward
    "waist_roll": (-0.70, 0.70, 100.0, 8.0),
    "head_yaw": (-1.40, 1.40, 5.0, 6.0),
    "head_roll": (-0.35, 0.35, 5.0, 6.0),
    "head_pitch": (-0.52, 0.79, 5.0, 6.0),  # + = look down
    "shoulder_pitch": (-2.79, 1.92, 60.0, 10.0),  # - = arm forward / up
    "shoulder_roll": (-0.26, 3.05, 60.0, 10.0),  # left: + = out sideways; only a little inward
    "shoulder_yaw": (-2.62, 2.62, 40.0, 12.0),
    "elbow_pitch": (-2.27, 0.17, 30.0, 12.0),  # - = flexion
    "wrist_yaw": (-1.75, 1.75, 10.0, 16.0),
    "wrist_roll": (-0.96, 0.96, 10.0, 16.0),
    "wrist_pitch": (-0.61, 0.61, 10.0, 16.0),
    "thumb_proximal_yaw": (0.0, 1.30, 2.0, 5.0),  # + = thumb swings in front of the palm
    "thumb_proximal_pitch": (0.0, 0.60, 3.0, 5.0),  # + = flexion
    "thumb_intermediate": (0.0, 0.90, 2.0, 5.0),
    "thumb_distal": (0.0, 1.20, 1.0, 5.0),
    "index_metacarpal": (0.0, 0.30, 1.0, 5.0),  # + = spread toward the thumb
    "proximal": (0.0, 1.57, 3.0, 5.0),  # index, middle, ring, pinky: + = flexion
    "intermediate": (0.0, 1.65, 2.0, 5.0),
}

# Sides: (prefix, hand prefix, sign of y).
SIDES = (("left", "L", 1.0), ("right", "R", -1.0))

MATERIALS = (
    ("shell_white", (0.92, 0.92, 0.90, 1.0)),
    ("shell_grey", (0.55, 0.57, 0.60, 1.0)),
    ("joint_dark", (0.18, 0.18, 0.20, 1.0)),
    ("accent_blue", (0.15, 0.35, 0.75, 1.0)),
    ("visor_black", (0.05, 0.05, 0.07, 1.0)),
    ("sole_black", (0.08, 0.08, 0.08, 1.0)),
    ("hand_grey", (0.35, 0.36, 0.38, 1.0)),
    ("finger_grey", (0.62, 0.62, 0.64, 1.0)),
)

# --------------------------------------------------------------------------------------------
# Model building blocks
# --------------------------------------------------------------------------------------------


def box(size, xyz=(0.0, 0.0, 0.0)):
    return {"kind": "box", "size": tuple(size), "xyz": tuple(xyz), "along": "z"}


def cyl(radius, length, xyz=(0.0, 0.0, 0.0), along="z"):
    """A cylinder whose axis runs along the link's x, y or z axis."""
    return {"kind": "cylinder", "radius": radius, "length": length, "xyz": tuple(xyz),
            "along": along}


def sph(radius, xyz=(0.0, 0.0, 0.0)):
    return {"kind": "sphere", "radius": radius, "xyz": tuple(xyz), "along": "z"}


def seg_cyl(radius, z_top, z_bottom, x=0.0, y=0.0):
    """A vertical cylinder spanning z_bottom..z_top in the link frame."""
    return cyl(radius, z_top - z_bottom, (x, y, 0.5 * (z_top + z_bottom)))


def shape_inertia(shape, mass):
    """Principal moments (Ixx, Iyy, Izz) about the shape centre, in link axes (kg m^2)."""
    if shape["kind"] == "box":
        a, b, c = shape["size"]
        return (mass * (b * b + c * c) / 12.0, mass * (a * a + c * c) / 12.0,
                mass * (a * a + b * b) / 12.0)
    if shape["kind"] == "sphere":
        i = 0.4 * mass * shape["radius"] ** 2
        return (i, i, i)
    r, h = shape["radius"], shape["length"]
    axial = 0.5 * mass * r * r
    radial = mass * (3.0 * r * r + h * h) / 12.0
    return {"x": (axial, radial, radial), "y": (radial, axial, radial),
            "z": (radial, radial, axial)}[shape["along"]]


def link(name, mass, mass_shape, collisions=(), visuals=(), comment=""):
    """mass_shape: the solid whose centre is the centre of mass and whose inertia is used."""
    return {"name": name, "mass": mass, "mass_shape": mass_shape, "collisions": list(collisions),
            "visuals": list(visuals), "comment": comment}


def joint(name, parent, xyz, axis, limits, comment=""):
    lower, upper, effort, velocity = limits
    return {"name": name, "parent": parent, "child": name[: -len("_joint")] + "_link",
            "xyz": tuple(xyz), "axis": tuple(axis), "lower": lower, "upper": upper,
            "effort": effort, "velocity": velocity, "comment": comment}


def mirror(limits, s):
    """Left limits of a joint about +x or +z mapped to the right side (negated, swapped)."""
    lower, upper, effort, velocity = limits
    return limits if s > 0 else (-upper, -lower, effort, velocity)


X, Y, Z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)


def build_model():
    """Returns the ordered list of items: ("section", text) | ("link", L) | ("joint", J)."""
    items = []

    def section(text):
        items.append(("section", text))

    def add(j, l):
        items.append(("joint", j))
        items.append(("link", l))

    section("Pelvis: the root link (floating base; no joint to a world link). Standing "
            "straight, its origin is %s m above the soles." % fmt(PELVIS_Z))
    items.append(("link", link(
        "pelvis", 6.0, box(PELVIS_BOX, (0.02, 0.0, 0.0)),
        collisions=[box(PELVIS_BOX)],
        visuals=[(box(PELVIS_BOX), "shell_grey"),
                 (box((0.004, 0.20, 0.06), (0.5 * PELVIS_BOX[0] + 0.002, 0.0, 0.02)),
                  "accent_blue")],
        comment="Hip housing; mass centre 2 cm forward (actuator drivers).")))

    # ---- Legs -------------------------------------------------------------------------------
    for side, _, s in SIDES:
        p = side + "_"
        section("%s leg: hip roll -> hip yaw -> hip pitch (thigh) -> knee (shank) -> ankle "
                "pitch -> ankle roll (foot)." % side.capitalize())
        add(joint(p + "hip_roll_joint", "pelvis", (HIP_X, s * HIP_Y, HIP_ROLL_DZ), X,
                  mirror(LIMITS["hip_roll"], s),
                  "+ swings the leg toward +y (%s)." % ("out" if s > 0 else "in")),
            link(p + "hip_roll_link", 1.2, cyl(0.05, 0.10, along="x"),
                 visuals=[(cyl(0.05, 0.10, along="x"), "joint_dark")],
                 comment="Hip roll actuator; no collision geometry."))
        add(joint(p + "hip_yaw_joint", p + "hip_roll_link", (0.0, 0.0, HIP_YAW_DZ), Z,
                  LIMITS["hip_yaw"], "+ turns the toes toward +y."),
            link(p + "hip_yaw_link", 1.3, cyl(0.05, 0.06, (0.0, 0.0, -0.01)),
                 visuals=[(cyl(0.05, 0.06, (0.0, 0.0, -0.01)), "joint_dark")],
                 comment="Hip yaw actuator; no collision geometry."))
        thigh = seg_cyl(THIGH_R, -0.03, -0.35)
        add(joint(p + "hip_pitch_joint", p + "hip_yaw_link", (0.0, 0.0, HIP_PITCH_DZ), Y,
                  LIMITS["hip_pitch"], "- = flexion (leg forward)."),
            link(p + "hip_pitch_link", 4.0, thigh, collisions=[thigh],
                 visuals=[(cyl(0.055, 0.10, along="y"), "joint_dark"), (thigh, "shell_white")],
                 comment="Thigh."))
        shank = seg_cyl(SHANK_R, -0.03, -0.33)
        add(joint(p + "knee_pitch_joint", p + "hip_pitch_link", (0.0, 0.0, -THIGH_LEN), Y,
                  LIMITS["knee_pitch"], "+ = flexion (foot goes backward)."),
            link(p + "knee_pitch_link", 2.4, shank, collisions=[shank],
                 visuals=[(cyl(0.05, 0.10, along="y"), "joint_dark"), (shank, "shell_white")],
                 comment="Shank."))
        add(joint(p + "ankle_pitch_joint", p + "knee_pitch_link", (0.0, 0.0, -SHANK_LEN), Y,
                  LIMITS["ankle_pitch"], "+ = toes down, - = toes up."),
            link(p + "ankle_pitch_link", 0.3, cyl(0.03, 0.07, along="y"),
                 visuals=[(cyl(0.03, 0.07, along="y"), "joint_dark")],
                 comment="Ankle cross; no collision geometry."))
        sole = box(FOOT_BOX, (FOOT_X, 0.0, -ANKLE_Z + 0.5 * FOOT_BOX[2]))
        add(joint(p + "ankle_roll_joint", p + "ankle_pitch_link", (0.0, 0.0, 0.0), X,
                  LIMITS["ankle_roll"], "+ lifts the foot's +y edge."),
            link(p + "ankle_roll_link", 1.0, sole, collisions=[sole],
                 visuals=[(sole, "sole_black"),
                          (box((0.12, 0.08, 0.04), (0.02, 0.0, -0.02)), "shell_white")],
                 comment="Foot: the sole box's underside is the contact surface."))

    # ---- Waist and head -------------------------------------------------------------------
    section("Waist and head: waist yaw -> waist pitch -> waist roll (torso) -> head yaw -> "
            "head roll -> head pitch (head).")
    add(joint("waist_yaw_joint", "pelvis", (0.0, 0.0, WAIST_YAW_DZ), Z, LIMITS["waist_yaw"],
              "+ turns the torso toward +y."),
        link("waist_yaw_link", 1.0, cyl(0.07, 0.05, (0.0, 0.0, 0.015)),
             visuals=[(cyl(0.07, 0.05, (0.0, 0.0, 0.015)), "joint_dark")],
             comment="Waist yaw actuator; no collision geometry."))
    add(joint("waist_pitch_joint", "waist_yaw_link", (0.0, 0.0, WAIST_PITCH_DZ), Y,
              LIMITS["waist_pitch"], "+ = bend forward."),
        link("waist_pitch_link", 1.0, cyl(0.05, 0.14, along="y"),
             visuals=[(cyl(0.05, 0.14, along="y"), "joint_dark")],
             comment="Waist pitch actuator; no collision geometry."))
    torso = box(TORSO_BOX, (0.0, 0.0, TORSO_BOX_Z))
    add(joint("waist_roll_joint", "waist_pitch_link", (0.0, 0.0, 0.0), X, LIMITS["waist_roll"],
              "+ tilts the torso toward -y."),
        link("waist_roll_link", 12.0, box(TORSO_BOX, (TORSO_MASS_X, 0.0, TORSO_BOX_Z)),
             collisions=[torso],
             visuals=[(torso, "shell_white"),
                      (box((0.004, 0.18, 0.12), (0.5 * TORSO_BOX[0] + 0.002, 0.0, 0.25)),
                       "accent_blue")],
             comment="Torso (chest). Mass centre %s m ahead of the shell centre (battery and "
                     "computer in the chest)." % fmt(TORSO_MASS_X)))
    add(joint("head_yaw_joint", "waist_roll_link", (0.0, 0.0, NECK_DZ), Z, LIMITS["head_yaw"],
              "+ = look toward +y."),
        link("head_yaw_link", 0.3, cyl(0.035, 0.05, (0.0, 0.0, 0.015)),
             visuals=[(cyl(0.035, 0.05, (0.0, 0.0, 0.015)), "joint_dark")],
             comment="Neck; no collision geometry."))
    add(joint("head_roll_joint", "head_yaw_link", (0.0, 0.0, HEAD_ROLL_DZ), X,
              LIMITS["head_roll"], "+ tilts the head toward -y."),
        link("head_roll_link", 0.25, cyl(0.03, 0.05, along="x"),
             visuals=[(cyl(0.03, 0.05, along="x"), "joint_dark")],
             comment="Neck roll actuator; no collision geometry."))
    head = sph(HEAD_R, HEAD_CENTRE)
    add(joint("head_pitch_joint", "head_roll_link", (0.0, 0.0, HEAD_PITCH_DZ), Y,
              LIMITS["head_pitch"], "+ = look down."),
        link("head_pitch_link", 2.5, sph(HEAD_R, (HEAD_CENTRE[0] + 0.01, 0.0, HEAD_CENTRE[2])),
             collisions=[head],
             visuals=[(head, "shell_white"),
                      (box((0.03, 0.14, 0.055), (0.09, 0.0, HEAD_CENTRE[2] + 0.01)),
                       "visor_black")],
             comment="Head; its sphere top is the top of the robot."))

    # ---- Arms and hands -------------------------------------------------------------------
    for side, h, s in SIDES:
        p = side + "_"
        section("%s arm: shoulder pitch -> shoulder roll -> shoulder yaw (upper arm) -> elbow "
                "(forearm) -> wrist yaw -> wrist roll -> wrist pitch (palm)." % side.capitalize())
        sx, sy, sz = SHOULDER_XYZ
        add(joint(p + "shoulder_pitch_joint", "waist_roll_link", (sx, s * sy, sz), Y,
                  LIMITS["shoulder_pitch"], "- = arm forward and up."),
            link(p + "shoulder_pitch_link", 1.0, cyl(0.045, 0.07, (0.0, s * 0.01, 0.0), "y"),
                 visuals=[(cyl(0.045, 0.07, (0.0, s * 0.01, 0.0), "y"), "joint_dark")],
                 comment="Shoulder pitch actuator; no collision geometry."))
        add(joint(p + "shoulder_roll_joint", p + "shoulder_pitch_link",
                  (0.0, s * SHOULDER_ROLL_DY, 0.0), X, mirror(LIMITS["shoulder_roll"], s),
                  "+ swings the arm toward +y (%s)." % ("out" if s > 0 else "in")),
            link(p + "shoulder_roll_link", 0.9, cyl(0.045, 0.09, along="x"),
                 visuals=[(sph(0.05), "shell_white")],
                 comment="Shoulder roll actuator (shoulder cap); no collision geometry."))
        upper = seg_cyl(UPPER_ARM_R, 0.04, -0.21)
        add(joint(p + "shoulder_yaw_joint", p + "shoulder_roll_link", (0.0, 0.0, SHOULDER_YAW_DZ),
                  Z, LIMITS["shoulder_yaw"], "+ turns the forearm (elbow bent) toward +y."),
            link(p + "shoulder_yaw_link", 1.5, upper, collisions=[upper],
                 visuals=[(upper, "shell_white")], comment="Upper arm."))
        fore = seg_cyl(FOREARM_R, -0.02, -0.235)
        add(joint(p + "elbow_pitch_joint", p + "shoulder_yaw_link", (0.0, 0.0, UPPER_ARM_DZ), Y,
                  LIMITS["elbow_pitch"], "- = flexion (forearm forward and up)."),
            link(p + "elbow_pitch_link", 1.0, fore, collisions=[fore],
                 visuals=[(cyl(0.042, 0.09, along="y"), "joint_dark"), (fore, "shell_white")],
                 comment="Forearm."))
        add(joint(p + "wrist_yaw_joint", p + "elbow_pitch_link", (0.0, 0.0, FOREARM_YAW_DZ), Z,
                  LIMITS["wrist_yaw"], "+ turns the palm about the forearm axis toward +y."),
            link(p + "wrist_yaw_link", 0.4, cyl(0.03, 0.08, (0.0, 0.0, -0.06)),
                 visuals=[(cyl(0.03, 0.08, (0.0, 0.0, -0.06)), "joint_dark")],
                 comment="Forearm rotation actuator; no collision geometry."))
        add(joint(p + "wrist_roll_joint", p + "wrist_yaw_link", (0.0, 0.0, FOREARM_ROLL_DZ), X,
                  LIMITS["wrist_roll"], "+ swings the hand toward +y."),
            link(p + "wrist_roll_link", 0.25, cyl(0.022, 0.05, along="x"),
                 visuals=[(cyl(0.022, 0.05, along="x"), "joint_dark")],
                 comment="Wrist cross; no collision geometry."))
        palm = box(PALM_BOX, (0.0, 0.0, PALM_Z))
        palm_name = p + "wrist_pitch_link"
        add(joint(p + "wrist_pitch_joint", p + "wrist_roll_link", (0.0, 0.0, 0.0), Y,
                  LIMITS["wrist_pitch"], "+ swings the fingers backward (-x)."),
            link(palm_name, 0.35, palm, collisions=[palm], visuals=[(palm, "hand_grey")],
                 comment="Palm; faces the thigh (%sy), thumb forward." % ("-" if s > 0 else "+")))

        # Flexion curls a finger toward the palm face: -y on the left hand, +y on the right.
        flex = (-s, 0.0, 0.0)
        section("%s hand (%s_ prefix): thumb 4, index 3, middle 2, ring 2, pinky 2 joints. "
                "Finger flexion axes are mirrored so + = flexion on both hands."
                % (side.capitalize(), h))
        hp = h + "_"
        add(joint(hp + "thumb_proximal_yaw_joint", palm_name, THUMB_YAW_XYZ, (0.0, 0.0, -s),
                  LIMITS["thumb_proximal_yaw"],
                  "+ swings the thumb around in front of the palm (opposition)."),
            link(hp + "thumb_proximal_yaw_link", 0.02,
                 cyl(0.009, THUMB_PITCH_XYZ[0], (0.5 * THUMB_PITCH_XYZ[0], 0.0, -0.004), "x"),
                 visuals=[(cyl(0.009, THUMB_PITCH_XYZ[0],
                               (0.5 * THUMB_PITCH_XYZ[0], 0.0, -0.004), "x"), "joint_dark")],
                 comment="Thumb base; no collision geometry."))
        thumb_parent = hp + "thumb_proximal_yaw_link"
        thumb_xyz = THUMB_PITCH_XYZ
        for k, part in enumerate(("thumb_proximal_pitch", "thumb_intermediate", "thumb_distal")):
            length, radius = THUMB_LEN[k], THUMB_R[k]
            seg = seg_cyl(radius, -0.002, -length + 0.002)
            vis = [(seg, "finger_grey")]
            if k == 2:
                vis.append((sph(radius, (0.0, 0.0, -length + 0.002 + radius * 0.5)),
                            "finger_grey"))
            add(joint(hp + part + "_joint", thumb_parent, thumb_xyz, Y, LIMITS[part],
                      "+ = flexion (toward the fingers / palm)."),
                link(hp + part + "_link", (0.02, 0.015, 0.01)[k], seg, collisions=[seg],
                     visuals=vis, comment="Thumb segment."))
            thumb_parent = hp + part + "_link"
            thumb_xyz = (0.0, 0.0, -length)

        for finger in ("index", "middle", "ring", "pinky"):
            fx, r = FINGER_X[finger], FINGER_R[finger]
            parent = palm_name
            base = (fx, 0.0, KNUCKLE_Z)
            if finger == "index":
                add(joint(hp + "index_metacarpal_joint", palm_name,
                          (fx, 0.0, KNUCKLE_Z + INDEX_METACARPAL_DZ), (0.0, -1.0, 0.0),
                          LIMITS["index_metacarpal"], "+ spreads the index toward the thumb."),
                    link(hp + "index_metacarpal_link", 0.01, sph(0.008),
                         visuals=[(sph(0.008), "joint_dark")],
                         comment="Index spread pivot; no collision geometry."))
                parent = hp + "index_metacarpal_link"
                base = (0.0, 0.0, -INDEX_METACARPAL_DZ)
            lp, li = FINGER_PROXIMAL_LEN[finger], FINGER_INTERMEDIATE_LEN[finger]
            prox = seg_cyl(r, -0.002, -lp + 0.002)
            add(joint(hp + finger + "_proximal_joint", parent, base, flex, LIMITS["proximal"],
                      "+ = flexion."),
                link(hp + finger + "_proximal_link", 0.02, prox, collisions=[prox],
                     visuals=[(prox, "finger_grey")], comment="Proximal phalanx."))
            inter = seg_cyl(r - 0.0005, -0.002, -li + 0.002)
            add(joint(hp + finger + "_intermediate_joint", hp + finger + "_proximal_link",
                      (0.0, 0.0, -lp), flex, LIMITS["intermediate"], "+ = flexion."),
                link(hp + finger + "_intermediate_link", 0.015, inter, collisions=[inter],
                     visuals=[(inter, "finger_grey"),
                              (sph(r - 0.0005, (0.0, 0.0, -li + 0.002 + 0.5 * (r - 0.0005))),
                               "finger_grey")],
                     comment="Intermediate and distal phalanx."))
    return items


# --------------------------------------------------------------------------------------------
# Markers (robot-side points for retargeting)
# --------------------------------------------------------------------------------------------


def build_markers():
    m = [("pelvis", "pelvis", (0.0, 0.0, 0.0), "pelvis origin"),
         ("waist", "pelvis", (0.0, 0.0, WAIST_YAW_DZ + WAIST_PITCH_DZ),
          "waist centre, where the waist pitch and roll axes cross on the yaw axis"),
         ("torso", "waist_roll_link", (0.0, 0.0, 0.22), "chest centre"),
         ("neck", "head_yaw_link", (0.0, 0.0, 0.0), "base of the neck, top of the torso"),
         ("head", "head_pitch_link", HEAD_CENTRE, "head sphere centre")]
    for side, _, _ in SIDES:
        p = side + "_"
        m.append((p + "shoulder", p + "shoulder_roll_link", (0.0, 0.0, 0.0),
                  "shoulder pitch/roll centre"))
    for side, _, _ in SIDES:
        p = side + "_"
        m.append((p + "elbow", p + "elbow_pitch_link", (0.0, 0.0, 0.0), "elbow axis"))
    for side, _, _ in SIDES:
        p = side + "_"
        m.append((p + "wrist", p + "wrist_pitch_link", (0.0, 0.0, 0.0), "wrist centre"))
    for side, _, _ in SIDES:
        p = side + "_"
        m.append((p + "hand", p + "wrist_pitch_link", (0.0, 0.0, -0.08),
                  "palm centre near the knuckles"))
    for side, _, _ in SIDES:
        p = side + "_"
        m.append((p + "hip", p + "hip_pitch_link", (0.0, 0.0, 0.0), "hip centre"))
    for side, _, _ in SIDES:
        p = side + "_"
        m.append((p + "knee", p + "knee_pitch_link", (0.0, 0.0, 0.0), "knee axis"))
    for side, _, _ in SIDES:
        p = side + "_"
        m.append((p + "ankle", p + "ankle_roll_link", (0.0, 0.0, 0.0), "ankle centre"))
    for side, _, _ in SIDES:
        p = side + "_"
        m.append((p + "foot", p + "ankle_roll_link", (FOOT_X, 0.0, -ANKLE_Z), "sole centre"))
    for side, _, _ in SIDES:
        p = side + "_"
        m.append((p + "toe", p + "ankle_roll_link",
                  (FOOT_X + 0.5 * FOOT_BOX[0], 0.0, -ANKLE_Z), "sole front edge"))
    return m


# --------------------------------------------------------------------------------------------
# Writers
# --------------------------------------------------------------------------------------------


def fmt(x, digits=6):
    """Fixed-point, trailing zeros trimmed, never '-0'."""
    if abs(x) < 0.5 * 10.0 ** (-digits):
        return "0"
    s = ("%.*f" % (digits, x)).rstrip("0").rstrip(".")
    return "0" if s in ("", "-0") else s


def fmt_inertia(x):
    return "%.6g" % x


def fmt_vec(v, digits=6):
    return " ".join(fmt(c, digits) for c in v)


def shape_origin(shape):
    rpy = {"x": (0.0, HALF_PI, 0.0), "y": (HALF_PI, 0.0, 0.0), "z": (0.0, 0.0, 0.0)}
    return '<origin xyz="%s" rpy="%s"/>' % (fmt_vec(shape["xyz"]),
                                            fmt_vec(rpy[shape["along"]], 9))


def shape_geometry(shape):
    if shape["kind"] == "box":
        return '<box size="%s"/>' % fmt_vec(shape["size"])
    if shape["kind"] == "sphere":
        return '<sphere radius="%s"/>' % fmt(shape["radius"])
    return '<cylinder radius="%s" length="%s"/>' % (fmt(shape["radius"]), fmt(shape["length"]))


def urdf_text(items):
    out = ['<?xml version="1.0"?>',
           "<!--",
           "  humanoid58: Rehearse's own 58-DoF adult humanoid (GR1-class), written from scratch.",
           "  GENERATED by make_humanoid58.py: edit the generator and rerun it, not this file.",
           "",
           "  Frames: z up, x forward, y left. Every link frame is parallel to the pelvis frame at",
           "  q = 0 (standing straight, arms hanging, palms facing the thighs), so joint",
           "  origins are pure translations. Root link: pelvis (floating base). All 58 joints",
           "  are revolute.",
           "  Axes: pitch about +y, roll about +x, yaw about +z on both sides (so the limits of",
           "  roll joints mirror between sides);",
           "  finger flexion axes mirror (-x left, +x right) so that + is flexion on both hands.",
           "  Signs: hip_pitch - = leg forward; knee_pitch + = flexion; elbow_pitch - = flexion;",
           "  shoulder_pitch - = arm forward; ankle_pitch + = toes down; head_pitch + = look down.",
           "  Standing: pelvis origin %s m above the soles; soles at z = 0, head top at %s m." % (
               fmt(PELVIS_Z), fmt(PELVIS_Z + WAIST_YAW_DZ + WAIST_PITCH_DZ + NECK_DZ
                                  + HEAD_ROLL_DZ + HEAD_PITCH_DZ + HEAD_CENTRE[2] + HEAD_R)),
           "  Inertias are those of the solid named in each link's comment (box, cylinder or",
           "  sphere formulas about the centre of mass). Links without <collision> are on purpose:",
           "  self-collision is filtered by the nearest ancestor that has collision geometry.",
           "-->",
           '<robot name="%s">' % ROBOT_NAME,
           ""]
    out.append("  <!-- Materials -->")
    for name, rgba in MATERIALS:
        out.append('  <material name="%s"><color rgba="%s"/></material>' % (name, fmt_vec(rgba, 3)))
    for kind, item in items:
        if kind == "section":
            out.append("")
            out.append("  <!-- " + "=" * 86 + " -->")
            for line in textwrap.wrap(item, 86):
                out.append("  <!-- %s -->" % line.ljust(86))
            out.append("  <!-- " + "=" * 86 + " -->")
        elif kind == "joint":
            j = item
            out.append("")
            out.append('  <joint name="%s" type="revolute">' % j["name"])
            if j["comment"]:
                out.append("    <!-- %s -->" % j["comment"])
            out.append('    <parent link="%s"/>' % j["parent"])
            out.append('    <child link="%s"/>' % j["child"])
            out.append('    <origin xyz="%s" rpy="0 0 0"/>' % fmt_vec(j["xyz"]))
            out.append('    <axis xyz="%s"/>' % fmt_vec(j["axis"]))
            out.append('    <limit lower="%s" upper="%s" effort="%s" velocity="%s"/>' % (
                fmt(j["lower"]), fmt(j["upper"]), fmt(j["effort"]), fmt(j["velocity"])))
            out.append("  </joint>")
        else:
            l = item
            ms = l["mass_shape"]
            ixx, iyy, izz = shape_inertia(ms, l["mass"])
            if ms["kind"] == "box":
                solid = "box %s" % fmt_vec(ms["size"])
            elif ms["kind"] == "sphere":
                solid = "sphere r %s" % fmt(ms["radius"])
            else:
                solid = "cylinder r %s l %s along %s" % (fmt(ms["radius"]), fmt(ms["length"]),
                                                         ms["along"])
            out.append('  <link name="%s">' % l["name"])
            for line in textwrap.wrap("%s Mass model: %s." % (l["comment"], solid), 84):
                out.append("    <!-- %s -->" % line)
            out.append("    <inertial>")
            out.append('      <origin xyz="%s" rpy="0 0 0"/>' % fmt_vec(ms["xyz"]))
            out.append('      <mass value="%s"/>' % fmt(l["mass"]))
            out.append('      <inertia ixx="%s" ixy="0" ixz="0" iyy="%s" iyz="0" izz="%s"/>' % (
                fmt_inertia(ixx), fmt_inertia(iyy), fmt_inertia(izz)))
            out.append("    </inertial>")
            for shape, material in l["visuals"]:
                out.append("    <visual>")
                out.append("      " + shape_origin(shape))
                out.append("      <geometry>%s</geometry>" % shape_geometry(shape))
                out.append('      <material name="%s"/>' % material)
                out.append("    </visual>")
            for shape in l["collisions"]:
                out.append("    <collision>")
                out.append("      " + shape_origin(shape))
                out.append("      <geometry>%s</geometry>" % shape_geometry(shape))
                out.append("    </collision>")
            out.append("  </link>")
    out.append("")
    out.append("</robot>")
    out.append("")
    return "\n".join(out)


def markers_text(markers):
    out = ["# humanoid58 markers: named robot-side points for retargeting and reports.",
           "# GENERATED by make_humanoid58.py; edit the generator, not this file.",
           "# position: metres, in the frame of `link` (link frames are parallel to the pelvis",
           "# frame at q = 0: x forward, y left, z up). Foot markers lie at the sole centre",
           "# (z = 0 when standing); hand markers at the palm centre near the knuckles.",
           "markers:"]
    for name, lk, pos, comment in markers:
        out.append("  - name: %s" % name)
        out.append("    link: %s" % lk)
        out.append("    position: [%s]   # %s" % (", ".join(
            "%.4f" % c if abs(c) >= 5e-5 else "0.0" for c in pos), comment))
    out.append("")
    return "\n".join(out)


# --------------------------------------------------------------------------------------------
# URDF reading, kinematics and geometry (used by --check and for the README numbers)
# --------------------------------------------------------------------------------------------


def vec(text, n=3):
    vals = [float(v) for v in text.split()]
    if len(vals) != n:
        raise ValueError("expected %d numbers, found '%s'" % (n, text))
    return vals


def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def mat_vec(a, v):
    return [a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2] for i in range(3)]


def mat_t_vec(a, v):
    return [a[0][i] * v[0] + a[1][i] * v[1] + a[2][i] * v[2] for i in range(3)]


def add3(a, b):
    return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]


def sub3(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def dot3(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def norm3(a):
    return math.sqrt(dot3(a, a))


def rpy_matrix(rpy):
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p),
                              math.cos(y), math.sin(y))
    rx = [[1, 0, 0], [0, cr, -sr], [0, sr, cr]]
    ry = [[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]]
    rz = [[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]]
    return mat_mul(rz, mat_mul(ry, rx))


def axis_angle(axis, angle):
    x, y, z = axis
    c, s, t = math.cos(angle), math.sin(angle), 1.0 - math.cos(angle)
    return [[c + x * x * t, x * y * t - z * s, x * z * t + y * s],
            [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
            [z * x * t - y * s, z * y * t + x * s, c + z * z * t]]


def parse_origin(elem):
    o = elem.find("origin") if elem is not None else None
    if o is None:
        return [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    return vec(o.get("xyz", "0 0 0")), vec(o.get("rpy", "0 0 0"))


def parse_geometry(elem):
    xyz, rpy = parse_origin(elem)
    g = elem.find("geometry")
    child = list(g)[0]
    shape = {"kind": child.tag, "xyz": xyz, "rpy": rpy}
    if child.tag == "box":
        shape["size"] = vec(child.get("size"))
    elif child.tag == "sphere":
        shape["radius"] = float(child.get("radius"))
    elif child.tag == "cylinder":
        shape["radius"] = float(child.get("radius"))
        shape["length"] = float(child.get("length"))
    else:
        raise ValueError("unsupported geometry <%s>" % child.tag)
    return shape


def read_urdf(text):
    """Parses URDF text into plain dicts (links by name, joints in file order)."""
    root = ET.fromstring(text)
    links, joints = {}, []
    for le in root.findall("link"):
        inertial = le.find("inertial")
        entry = {"name": le.get("name"), "mass": None, "com": None, "inertia": None,
                 "collisions": [parse_geometry(c) for c in le.findall("collision")],
                 "visuals": [parse_geometry(v) for v in le.findall("visual")]}
        if inertial is not None:
            com, com_rpy = parse_origin(inertial)
            entry["mass"] = float(inertial.find("mass").get("value"))
            entry["com"] = com
            entry["com_rpy"] = com_rpy
            ie = inertial.find("inertia")
            entry["inertia"] = {k: float(ie.get(k)) for k in
                                ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
        links[entry["name"]] = entry
    for je in root.findall("joint"):
        xyz, rpy = parse_origin(je)
        lim = je.find("limit")
        ax = je.find("axis")
        joints.append({
            "name": je.get("name"), "type": je.get("type"),
            "parent": je.find("parent").get("link"), "child": je.find("child").get("link"),
            "xyz": xyz, "rpy": rpy,
            "axis": vec(ax.get("xyz")) if ax is not None else [1.0, 0.0, 0.0],
            "limit": None if lim is None else {k: float(lim.get(k)) if lim.get(k) is not None
                                               else None
                                               for k in ("lower", "upper", "effort", "velocity")},
        })
    return {"name": root.get("name"), "links": links, "joints": joints}


def model_tree(model):
    parent_joint = {j["child"]: j for j in model["joints"]}
    roots = [n for n in model["links"] if n not in parent_joint]
    children = {}
    for j in model["joints"]:
        children.setdefault(j["parent"], []).append(j)
    return roots, parent_joint, children


def forward_kinematics(model, q, base_z=0.0):
    """World pose (R, p) of every link; the root link at (0, 0, base_z)."""
    roots, _, children = model_tree(model)
    poses = {roots[0]: ([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]], [0.0, 0.0, base_z])}
    stack = [roots[0]]
    while stack:
        name = stack.pop()
        r, p = poses[name]
        for j in children.get(name, []):
            r_joint = mat_mul(r, rpy_matrix(j["rpy"]))
            p_joint = add3(p, mat_vec(r, j["xyz"]))
            angle = q.get(j["name"], 0.0)
            poses[j["child"]] = (mat_mul(r_joint, axis_angle(j["axis"], angle)), p_joint)
            stack.append(j["child"])
    return poses


def world_shape(shape, pose):
    r, p = pose
    out = dict(shape)
    out["c"] = add3(p, mat_vec(r, shape["xyz"]))
    out["R"] = mat_mul(r, rpy_matrix(shape["rpy"]))
    if shape["kind"] == "box":
        out["bound"] = 0.5 * norm3(shape["size"])
    elif shape["kind"] == "sphere":
        out["bound"] = shape["radius"]
    else:
        out["bound"] = math.hypot(shape["radius"], 0.5 * shape["length"])
    return out


def project(shape, x):
    """Closest point of the solid shape to point x (exact for box, sphere, cylinder)."""
    l = mat_t_vec(shape["R"], sub3(x, shape["c"]))
    if shape["kind"] == "box":
        h = [0.5 * s for s in shape["size"]]
        l = [max(-h[i], min(h[i], l[i])) for i in range(3)]
    elif shape["kind"] == "sphere":
        n = norm3(l)
        if n > shape["radius"]:
            l = [c * shape["radius"] / n for c in l]
    else:
        half = 0.5 * shape["length"]
        l[2] = max(-half, min(half, l[2]))
        rho = math.hypot(l[0], l[1])
        if rho > shape["radius"]:
            l[0] *= shape["radius"] / rho
            l[1] *= shape["radius"] / rho
    return add3(shape["c"], mat_vec(shape["R"], l))


def support(shape, d):
    """max over the shape of d . x."""
    l = mat_t_vec(shape["R"], d)
    base = dot3(shape["c"], d)
    if shape["kind"] == "box":
        return base + sum(0.5 * shape["size"][i] * abs(l[i]) for i in range(3))
    if shape["kind"] == "sphere":
        return base + shape["radius"] * norm3(d)
    return base + shape["radius"] * math.hypot(l[0], l[1]) + 0.5 * shape["length"] * abs(l[2])


def shape_distance(a, b):
    """Certified lower bound on the distance between two solids (0 when they touch)."""
    gap = norm3(sub3(a["c"], b["c"])) - a["bound"] - b["bound"]
    if gap > 0.15:
        return gap  # bounding spheres already far apart (a valid lower bound)
    p = project(a, b["c"])
    for _ in range(2000):
        q = project(b, p)
        p_next = project(a, q)
        moved = norm3(sub3(p_next, p))
        p = p_next
        if moved < 1e-12:
            break
    q = project(b, p)
    d = norm3(sub3(q, p))
    if d < 1e-9:
        return 0.0
    n = [c / d for c in sub3(q, p)]
    # Support planes along n: every point of a has n.x <= support(a, n), every point of b has
    # n.x >= -support(b, -n), so their gap bounds the distance from below.
    lower = -support(b, [-c for c in n]) - support(a, n)
    return max(0.0, lower)


def nearest_geometric_ancestor(model, name):
    _, parent_joint, _ = model_tree(model)
    cur = name
    while cur in parent_joint:
        cur = parent_joint[cur]["parent"]
        if model["links"][cur]["collisions"]:
            return cur
    return None


def link_groups(name):
    """Clearance categories of a link: arm (arm, hand, fingers), body (pelvis, torso,
    thighs), left_leg / right_leg (thigh, shank, foot)."""
    groups = set()
    if name.startswith(("L_", "R_")) or any(k in name for k in (
            "shoulder_yaw_link", "elbow_pitch_link", "wrist_pitch_link")):
        groups.add("arm")
    if name in ("pelvis", "waist_roll_link") or name.endswith("hip_pitch_link"):
        groups.add("body")
    for side in ("left", "right"):
        if name.startswith(side + "_") and any(k in name for k in ("hip", "knee", "ankle")):
            groups.add(side + "_leg")
    return groups


def clearance_report(model, q):
    """Per pair of collision links: minimum shape distance. Returns a list of dicts."""
    poses = forward_kinematics(model, q)
    names = [n for n in model["links"] if model["links"][n]["collisions"]]
    shapes = {n: [world_shape(s, poses[n]) for s in model["links"][n]["collisions"]]
              for n in names}
    nga = {n: nearest_geometric_ancestor(model, n) for n in names}
    pairs = []
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            adjacent = nga[a] == b or nga[b] == a
            d = min(shape_distance(sa, sb) for sa in shapes[a] for sb in shapes[b])
            pairs.append({"a": a, "b": b, "adjacent": adjacent, "distance": d,
                          "groups": (link_groups(a), link_groups(b))})
    return pairs


def summarize_clearance(pairs):
    def best(selected):
        selected = list(selected)
        return min(selected, key=lambda e: e["distance"]) if selected else None

    def between(e, g, h):
        ga, gb = e["groups"]
        return (g in ga and h in gb) or (h in ga and g in gb)

    return {
        "non_adjacent": best(e for e in pairs if not e["adjacent"]),
        "arm_body": best(e for e in pairs if between(e, "arm", "body")),
        "leg_leg": best(e for e in pairs if between(e, "left_leg", "right_leg")),
        "overlaps": [e for e in pairs if not e["adjacent"] and e["distance"] <= 0.0],
        "count": sum(1 for e in pairs if not e["adjacent"]),
    }


MODERATE_POSE = {
    "left_shoulder_pitch_joint": -HALF_PI, "right_shoulder_pitch_joint": -HALF_PI,
    "left_elbow_pitch_joint": -HALF_PI, "right_elbow_pitch_joint": -HALF_PI,
}


def mass_properties(model, q):
    poses = forward_kinematics(model, q)
    total, moment = 0.0, [0.0, 0.0, 0.0]
    for n, l in model["links"].items():
        if l["mass"] is None:
            continue
        r, p = poses[n]
        c = add3(p, mat_vec(r, l["com"]))
        total += l["mass"]
        moment = add3(moment, [l["mass"] * v for v in c])
    return total, [v / total for v in moment]


def extents(model, q, which="collisions"):
    poses = forward_kinematics(model, q)
    lo, hi = float("inf"), float("-inf")
    for n, l in model["links"].items():
        for s in l[which]:
            w = world_shape(s, poses[n])
            hi = max(hi, support(w, [0.0, 0.0, 1.0]))
            lo = min(lo, -support(w, [0.0, 0.0, -1.0]))
    return lo, hi


def support_polygon(model, q, foot_links):
    """Axis-aligned bounds of the sole boxes at q (feet flat and parallel)."""
    poses = forward_kinematics(model, q)
    xs, ys = [], []
    for n in foot_links:
        for s in model["links"][n]["collisions"]:
            w = world_shape(s, poses[n])
            xs += [-support(w, [-1.0, 0.0, 0.0]), support(w, [1.0, 0.0, 0.0])]
            ys += [-support(w, [0.0, -1.0, 0.0]), support(w, [0.0, 1.0, 0.0])]
    return min(xs), max(xs), min(ys), max(ys)


def analyse(model):
    """Numbers for the README and the check, from a parsed URDF (pelvis at the origin)."""
    q0 = {}
    lo, hi = extents(model, q0)
    vlo, vhi = extents(model, q0, "visuals")
    standing_z = -lo
    mass, com = mass_properties(model, q0)
    com[2] += standing_z
    poly = support_polygon(model, q0, ("left_ankle_roll_link", "right_ankle_roll_link"))
    zero = summarize_clearance(clearance_report(model, q0))
    moderate = summarize_clearance(clearance_report(model, MODERATE_POSE))
    return {"standing_z": standing_z, "height": hi - lo, "visual_low": vlo - lo,
            "visual_high": vhi - lo, "mass": mass, "com": com, "polygon": poly, "zero": zero,
            "moderate": moderate, "joints": len(model["joints"])}


# --------------------------------------------------------------------------------------------
# README
# --------------------------------------------------------------------------------------------


def joint_table(model):
    rows = ["| # | joint | parent link | child link | axis | lower (rad) | upper (rad) | "
            "velocity (rad/s) | effort (N·m) |",
            "|---|---|---|---|---|---|---|---|---|"]
    for i, j in enumerate(model["joints"], 1):
        lim = j["limit"]
        rows.append("| %d | `%s` | `%s` | `%s` | %s | %s | %s | %s | %s |" % (
            i, j["name"], j["parent"], j["child"], fmt_vec(j["axis"], 3),
            "%.2f" % lim["lower"], "%.2f" % lim["upper"], fmt(lim["velocity"]),
            fmt(lim["effort"])))
    return "\n".join(rows)


def link_table(model):
    rows = ["| link | mass (kg) | collision |", "|---|---|---|"]
    for n, l in model["links"].items():
        kinds = ", ".join(s["kind"] for s in l["collisions"]) or "none"
        rows.append("| `%s` | %s | %s |" % (n, fmt(l["mass"], 3), kinds))
    return "\n".join(rows)


def pair_text(e):
    return "%.1f mm (`%s` – `%s`)" % (1000.0 * e["distance"], e["a"], e["b"])


def readme_text(model, stats, markers):
    com = stats["com"]
    x0, x1, y0, y1 = stats["polygon"]
    z, m = stats["zero"], stats["moderate"]
    marker_rows = "\n".join("| `%s` | `%s` | %s | %s |" % (n, lk, fmt_vec(p, 4), c)
                            for n, lk, p, c in markers)
    values = dict(
        height=stats["height"], mass=stats["mass"], standing_z=stats["standing_z"],
        com_x=com[0], com_y=abs(com[1]) if abs(com[1]) < 5e-7 else com[1], com_z=com[2],
        poly_x0=x0, poly_x1=x1, poly_y0=y0, poly_y1=y1, poly_cx=0.5 * (x0 + x1),
        z_min=pair_text(z["non_adjacent"]), z_arm=pair_text(z["arm_body"]),
        z_leg=pair_text(z["leg_leg"]), z_count=z["count"],
        m_min=pair_text(m["non_adjacent"]), m_arm=pair_text(m["arm_body"]),
        m_leg=pair_text(m["leg_leg"]), joint_table=joint_table(model),
        link_table=link_table(model), marker_rows=marker_rows,
        n_links=len(model["links"]),
        thigh=THIGH_LEN, shank=SHANK_LEN, ankle=ANKLE_Z,
        upper=-(SHOULDER_YAW_DZ + UPPER_ARM_DZ), fore=-(FOREARM_YAW_DZ + FOREARM_ROLL_DZ),
        palm=-KNUCKLE_Z,
        finger_min=min(FINGER_PROXIMAL_LEN[f] + FINGER_INTERMEDIATE_LEN[f] for f in FINGER_X),
        finger_max=max(FINGER_PROXIMAL_LEN[f] + FINGER_INTERMEDIATE_LEN[f] for f in FINGER_X),
        hips=2.0 * HIP_Y, shoulders=2.0 * (SHOULDER_XYZ[1] + SHOULDER_ROLL_DY),
        foot=" × ".join("%.2f" % v for v in FOOT_BOX), heel=0.5 * FOOT_BOX[0] - FOOT_X,
        hip_back=-HIP_X,
        n_no_collision=sum(1 for l in model["links"].values() if not l["collisions"]))
    values["design_paragraph"] = textwrap.fill(DESIGN_PARAGRAPH.format(**values), 92)
    return README_TEMPLATE.format(**values)


DESIGN_PARAGRAPH = (
    "Place the floating base at pelvis = (0, 0, {standing_z:.3f}) with identity orientation"
    " and q = 0: the soles' undersides then lie exactly at z = 0. Segment lengths: hip "
    "pitch axis to knee {thigh:.2f} m, knee to ankle {shank:.2f} m, ankle axes {ankle:.2f} "
    "m above the sole, shoulder to elbow {upper:.2f} m, elbow to wrist {fore:.2f} m, palm "
    "{palm:.3f} m, fingers {finger_min:.3f}–{finger_max:.3f} m. Hip axes {hips:.2f} m "
    "apart, shoulders {shoulders:.2f} m apart. Each sole is a {foot} m box with the ankle "
    "{heel:.2f} m in front of the heel (over the rear third of the foot). The hips sit "
    "{hip_back:.2f} m behind the pelvis centre and the torso's battery and computer sit "
    "forward in the chest, so the centre of mass projects close to the middle of the feet.")


README_TEMPLATE = """# humanoid58 — Rehearse's 58-DoF humanoid

<!-- GENERATED by make_humanoid58.py: edit the generator and rerun it, not this file. -->

Our own adult humanoid of the GR1 class, written from scratch with primitive shapes (no
vendor files, no meshes). Files:

| file | what |
|---|---|
| `humanoid58.urdf` | the robot: {n_links} links, 58 revolute joints, primitive visual and collision shapes |
| `markers.yaml` | named robot-side points for retargeting (loaded beside the URDF) |
| `make_humanoid58.py` | generator of all three files; `--check` recomputes the numbers below |
| `README.md` | this file |

Regenerate with `python3 make_humanoid58.py`; check with `python3 make_humanoid58.py --check`
(standard-library Python; exits non-zero when a check fails).

## Design

| quantity | value |
|---|---|
| height standing straight (soles to head top) | {height:.3f} m |
| total mass | {mass:.2f} kg |
| standing pelvis height (pelvis origin above the soles) | {standing_z:.3f} m |
| centre of mass at q = 0, pelvis at (0, 0, {standing_z:.3f}) | ({com_x:.3f}, {com_y:.3f}, {com_z:.3f}) m |
| support polygon of the two soles at q = 0 | x {poly_x0:.3f} … {poly_x1:.3f} m (middle {poly_cx:.3f}), y {poly_y0:.3f} … {poly_y1:.3f} m |

{design_paragraph}

Masses are allotted per link and each inertia is the exact inertia of one solid (box,
cylinder or sphere, named in the link's comment in the URDF) about its centre, which is the
link's centre of mass: positive definite and satisfying the triangle inequality by
construction.

## Frames and sign conventions

- World and every link frame at q = 0: z up, x forward, y left. Link frames are parallel to
  the pelvis frame at q = 0, so every joint origin is a pure translation (rpy = 0).
- q = 0 is standing straight with the arms hanging at the sides, palms facing the thighs,
  thumbs forward, fingers straight.
- Axes: every `*_pitch_joint` turns about +y, every `*_roll_joint` about +x, every
  `*_yaw_joint` about +z — the same axis on the left and the right, so the limits of roll
  joints are mirrored between sides. Finger joints mirror their axes instead
  (−x on the left hand, +x on the right) so that + is flexion on both hands.
- Legs: `hip_pitch` − = flexion (leg forward), + = extension (leg backward). `knee_pitch`
  + = flexion (foot goes backward). `ankle_pitch` + = toes down, − = toes up (needed for
  squatting). `hip_roll` and `ankle_roll` + tilt toward +y: left hip + = abduction, right
  hip − = abduction; left hip roll is limited to −0.09 inward (right: +0.09) so the legs
  cannot cross far. `hip_yaw` + turns the toes toward +y.
- Waist and head: `waist_yaw` + turns the torso left; `waist_pitch` + bends forward;
  `waist_roll` + tilts the torso toward −y (right). `head_yaw` + looks left, `head_pitch`
  + looks down, `head_roll` + tilts the head toward −y.
- Arms: `shoulder_pitch` − raises the arm forward (−π/2 = horizontal forward),
  + swings it backward. `shoulder_roll` + swings the arm toward +y: on the left arm + is
  out sideways (up to 3.05), − a little inward (−0.26); the right arm mirrors this.
  `shoulder_yaw` + turns a bent forearm toward +y. `elbow_pitch` − = flexion (−π/2 with the
  upper arm hanging puts the forearm horizontal forward), + = slight over-extension (0.17).
  `wrist_yaw` turns the palm about the forearm axis, `wrist_roll` (about x) swings the hand
  toward/away from the thigh, `wrist_pitch` (about y) swings it forward/backward.
- Hands (`L_` on the left palm, `R_` on the right): proximal and intermediate joints
  + = flexion toward the palm face, 0 … 1.57 / 1.65 rad. `thumb_proximal_yaw` + swings the
  thumb around in front of the palm (opposition; axis −z left, +z right);
  `thumb_proximal_pitch`, `thumb_intermediate`, `thumb_distal` (about +y) + curl the thumb
  toward the fingers. `index_metacarpal` (about −y) + spreads the index toward the thumb.

## Collision geometry and the zero-pose clearance claim

Collision shapes are primitives only (box, cylinder, sphere). {n_no_collision} small joint
links carry mass and a visual but deliberately no collision geometry: hip roll, hip yaw, ankle
pitch, waist yaw, waist pitch, head yaw, head roll, shoulder pitch, shoulder roll, wrist
yaw, wrist roll, thumb yaw and index metacarpal. Self-collision is filtered by the nearest
ancestor that has geometry (thigh vs pelvis, torso vs pelvis, head vs torso, upper arm vs
torso, palm vs forearm, each finger's first segment vs the palm), which those links test.

Claim (recomputed by `--check`, shape distances certified as lower bounds):

- At q = 0 no two collision shapes of non-adjacent links overlap ({z_count} pairs checked);
  the closest pair is {z_min}.
- At q = 0 arms, hands and fingers keep ≥ 2 cm from torso, pelvis and thighs (adjacent pairs
  such as upper arm vs torso included): closest {z_arm}.
- At q = 0 the two legs and the two feet keep ≥ 2 cm: closest {z_leg}.
- Moderate pose (both `shoulder_pitch` = −π/2, both `elbow_pitch` = −π/2: arms forward,
  forearms up): non-adjacent closest {m_min}; arms vs body {m_arm}; legs {m_leg}.

Other poses are the safety gate's business: the limits allow contacts (e.g. inward
shoulder roll with the arm hanging, thumb opposition with curled fingers).

## Joints

Generated from `humanoid58.urdf` (angles in rad, velocity in rad/s, effort in N·m).

{joint_table}

## Links

{link_table}

## Markers

Positions in the frame of the named link (metres; link frames are parallel to the pelvis at
q = 0).

| marker | link | position | where |
|---|---|---|---|
{marker_rows}
"""


# --------------------------------------------------------------------------------------------
# Check
# --------------------------------------------------------------------------------------------

EXPECTED_JOINTS = (
    ["%s_%s_joint" % (side, j) for side, _, _ in SIDES
     for j in ("hip_roll", "hip_yaw", "hip_pitch", "knee_pitch", "ankle_pitch", "ankle_roll")]
    + ["waist_yaw_joint", "waist_pitch_joint", "waist_roll_joint", "head_yaw_joint",
       "head_roll_joint", "head_pitch_joint"]
    + ["%s_%s_joint" % (side, j) for side, _, _ in SIDES
       for j in ("shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow_pitch", "wrist_yaw",
                 "wrist_roll", "wrist_pitch")]
    + ["%s_%s_joint" % (h, j) for _, h, _ in SIDES
       for j in ("thumb_proximal_yaw", "thumb_proximal_pitch", "thumb_intermediate",
                 "thumb_distal", "index_metacarpal", "index_proximal", "index_intermediate",
                 "middle_proximal", "middle_intermediate", "ring_proximal", "ring_intermediate",
                 "pinky_proximal", "pinky_intermediate")])


def point_world(model, q, link_name, point):
    r, p = forward_kinematics(model, q)[link_name]
    return add3(p, mat_vec(r, point))


_SOLE = (FOOT_X, 0.0, -ANKLE_Z)
_TOE = (FOOT_X + 0.5 * FOOT_BOX[0], 0.0, -ANKLE_Z)
_FINGERTIP = (0.0, 0.0, -FINGER_INTERMEDIATE_LEN["index"])
_THUMB_TIP = (0.0, 0.0, -THUMB_LEN[2])
_NOSE = (HEAD_CENTRE[0] + HEAD_R, 0.0, HEAD_CENTRE[2])
_HAND = (0.0, 0.0, -0.08)

# (joint, angle, link, point in link, world axis 0/1/2, expected sign of motion, meaning)
SIGN_CHECKS = (
    ("left_hip_pitch_joint", -0.5, "left_ankle_roll_link", _SOLE, 0, 1, "leg forward"),
    ("left_knee_pitch_joint", 0.5, "left_ankle_roll_link", _SOLE, 0, -1, "foot backward"),
    ("right_knee_pitch_joint", 0.5, "right_ankle_roll_link", _SOLE, 0, -1, "foot backward"),
    ("left_ankle_pitch_joint", 0.3, "left_ankle_roll_link", _TOE, 2, -1, "toes down"),
    ("left_hip_roll_joint", 0.3, "left_ankle_roll_link", _SOLE, 1, 1, "left leg out"),
    ("right_hip_roll_joint", -0.3, "right_ankle_roll_link", _SOLE, 1, -1, "right leg out"),
    ("waist_pitch_joint", 0.3, "head_yaw_link", (0.0, 0.0, 0.0), 0, 1, "bend forward"),
    ("waist_yaw_joint", 0.3, "left_shoulder_roll_link", (0.0, 0.0, 0.0), 0, -1,
     "torso turns left"),
    ("head_pitch_joint", 0.3, "head_pitch_link", _NOSE, 2, -1, "look down"),
    ("head_yaw_joint", 0.3, "head_pitch_link", _NOSE, 1, 1, "look left"),
    ("left_shoulder_pitch_joint", -1.0, "left_wrist_pitch_link", _HAND, 0, 1, "arm forward"),
    ("left_shoulder_roll_joint", 1.0, "left_wrist_pitch_link", _HAND, 1, 1, "left arm out"),
    ("right_shoulder_roll_joint", -1.0, "right_wrist_pitch_link", _HAND, 1, -1,
     "right arm out"),
    ("left_elbow_pitch_joint", -1.0, "left_wrist_pitch_link", _HAND, 0, 1, "elbow flexion"),
    ("right_elbow_pitch_joint", -1.0, "right_wrist_pitch_link", _HAND, 0, 1, "elbow flexion"),
    ("L_index_proximal_joint", 0.8, "L_index_intermediate_link", _FINGERTIP, 1, -1,
     "left index curls toward the palm face (-y)"),
    ("R_index_proximal_joint", 0.8, "R_index_intermediate_link", _FINGERTIP, 1, 1,
     "right index curls toward the palm face (+y)"),
    ("L_thumb_proximal_yaw_joint", 1.0, "L_thumb_distal_link", _THUMB_TIP, 1, -1,
     "left thumb swings in front of the palm (-y)"),
    ("R_thumb_proximal_yaw_joint", 1.0, "R_thumb_distal_link", _THUMB_TIP, 1, 1,
     "right thumb swings in front of the palm (+y)"),
    ("L_thumb_proximal_pitch_joint", 0.5, "L_thumb_distal_link", _THUMB_TIP, 0, -1,
     "thumb curls toward the fingers (-x)"),
    ("L_index_metacarpal_joint", 0.3, "L_index_intermediate_link", _FINGERTIP, 0, 1,
     "index spreads toward the thumb (+x)"),
)


def read_markers(path):
    markers, cur = [], None
    with open(path) as f:
        for raw in f:
            line = raw.split("#", 1)[0].rstrip()
            s = line.strip()
            if s.startswith("- name:"):
                cur = {"name": s.split(":", 1)[1].strip()}
                markers.append(cur)
            elif s.startswith("link:") and cur is not None:
                cur["link"] = s.split(":", 1)[1].strip()
            elif s.startswith("position:") and cur is not None:
                inner = s.split(":", 1)[1].strip().strip("[]")
                cur["position"] = [float(v) for v in inner.split(",")]
    return markers


def run_check():
    failures = []

    def require(ok, message):
        print("  [%s] %s" % ("ok" if ok else "FAIL", message))
        if not ok:
            failures.append(message)

    with open(URDF_PATH) as f:
        model = read_urdf(f.read())
    links, joints = model["links"], model["joints"]
    roots, parent_joint, _ = model_tree(model)
    print("humanoid58 check: %s" % URDF_PATH)

    print("structure")
    require(roots == ["pelvis"], "single root link 'pelvis' (found %s)" % roots)
    require(len(joints) == 58, "joint count 58 (found %d)" % len(joints))
    require(sorted(j["name"] for j in joints) == sorted(EXPECTED_JOINTS),
            "joint names are exactly the 58 specified")
    require(all(j["type"] == "revolute" for j in joints), "every joint is revolute")
    require(all(j["child"] == j["name"][:-len("_joint")] + "_link" for j in joints),
            "every X_joint has child link X_link")
    require(len(links) == 59, "59 links (found %d)" % len(links))
    bad_axes = []
    for j in joints:
        a = j["axis"]
        if abs(norm3(a) - 1.0) > 1e-9:
            bad_axes.append(j["name"])
            continue
        tokens = j["name"].split("_")
        for token, idx in (("pitch", 1), ("roll", 0), ("yaw", 2)):
            if token in tokens and abs(abs(a[idx]) - 1.0) > 1e-9:
                bad_axes.append(j["name"])
    require(not bad_axes, "unit axes; pitch about y, roll about x, yaw about z %s" % (
        bad_axes or ""))
    bad_limits = [j["name"] for j in joints if j["limit"] is None
                  or None in j["limit"].values()
                  or not (j["limit"]["lower"] < j["limit"]["upper"])
                  or j["limit"]["effort"] <= 0 or j["limit"]["velocity"] <= 0
                  or not (j["limit"]["lower"] <= 0.0 <= j["limit"]["upper"])]
    require(not bad_limits, "limits: lower < upper, 0 inside, effort > 0, velocity > 0 %s" % (
        bad_limits or ""))
    bad_inertia = []
    for n, l in links.items():
        if l["mass"] is None or l["mass"] <= 0:
            bad_inertia.append(n + " (mass)")
            continue
        i = l["inertia"]
        m = [[i["ixx"], i["ixy"], i["ixz"]], [i["ixy"], i["iyy"], i["iyz"]],
             [i["ixz"], i["iyz"], i["izz"]]]
        d1 = m[0][0]
        d2 = m[0][0] * m[1][1] - m[0][1] ** 2
        d3 = (m[0][0] * (m[1][1] * m[2][2] - m[1][2] ** 2)
              - m[0][1] * (m[0][1] * m[2][2] - m[1][2] * m[0][2])
              + m[0][2] * (m[0][1] * m[1][2] - m[1][1] * m[0][2]))
        tri = (i["ixx"] + i["iyy"] >= i["izz"] and i["iyy"] + i["izz"] >= i["ixx"]
               and i["ixx"] + i["izz"] >= i["iyy"])
        if not (d1 > 0 and d2 > 0 and d3 > 0 and tri):
            bad_inertia.append(n)
    require(not bad_inertia, "every link: mass > 0, inertia positive definite, triangle "
                             "inequality %s" % (bad_inertia or ""))
    joint_links = ("hip_roll", "hip_yaw", "waist_yaw", "waist_pitch", "head_yaw", "head_roll",
                   "shoulder_pitch", "shoulder_roll", "wrist_yaw", "wrist_roll")
    small = [(n, l["mass"]) for n, l in links.items()
             if any(n.endswith(k + "_link") for k in joint_links)]
    require(all(0.2 <= m <= 1.5 for _, m in small),
            "small joint links weigh 0.2–1.5 kg (%d links)" % len(small))
    print("  links without collision geometry: %s" % ", ".join(
        n for n, l in links.items() if not l["collisions"]))

    stats = analyse(model)
    print("mass and posture (q = 0)")
    print("  total mass            %.3f kg" % stats["mass"])
    print("  standing pelvis height %.4f m (pelvis origin above the lowest sole point)"
          % stats["standing_z"])
    print("  standing height       %.4f m (collision shapes; visuals span %.4f .. %.4f m)"
          % (stats["height"], stats["visual_low"], stats["visual_high"]))
    com = stats["com"]
    x0, x1, y0, y1 = stats["polygon"]
    print("  centre of mass        (%.4f, %.4f, %.4f) m" % (com[0], com[1], com[2]))
    print("  support polygon       x %.4f .. %.4f (middle %.4f), y %.4f .. %.4f m" % (
        x0, x1, 0.5 * (x0 + x1), y0, y1))
    require(abs(stats["standing_z"] - PELVIS_Z) < 1e-9,
            "soles exactly at z = 0 with the pelvis at %s m" % fmt(PELVIS_Z))
    require(1.60 <= stats["height"] <= 1.70, "height about 1.65 m")
    require(stats["visual_low"] >= -1e-9 and stats["visual_high"] <= stats["height"] + 1e-9,
            "visuals stay within the collision height")
    require(50.0 <= stats["mass"] <= 60.0, "total mass about 55 kg")
    require(x0 < com[0] < x1 and abs(com[1]) < 0.01,
            "centre of mass over the support polygon, near y = 0")
    require(abs(com[0] - 0.5 * (x0 + x1)) < 0.02,
            "centre of mass within 2 cm of the polygon's middle in x (%.1f mm)"
            % (1000.0 * (com[0] - 0.5 * (x0 + x1))))
    require(0.90 <= com[2] <= 1.00, "centre of mass height 0.90–1.00 m")

    for label, key in (("zero pose (q = 0)", "zero"),
                       ("moderate pose (shoulder pitch -pi/2, elbow -pi/2)", "moderate")):
        c = stats[key]
        print("clearance, %s: %d non-adjacent pairs" % (label, c["count"]))
        print("  closest non-adjacent  %s" % pair_text(c["non_adjacent"]))
        print("  arms vs body          %s" % pair_text(c["arm_body"]))
        print("  leg vs leg            %s" % pair_text(c["leg_leg"]))
        require(not c["overlaps"], "no overlapping non-adjacent pair %s" % (
            ["%s-%s" % (e["a"], e["b"]) for e in c["overlaps"]] or ""))
        require(c["arm_body"]["distance"] >= 0.02, "arms/hands/fingers ≥ 2 cm from "
                                                   "torso/pelvis/thighs")
        require(c["leg_leg"]["distance"] >= 0.02, "legs and feet ≥ 2 cm apart")

    print("sign conventions (displacement of a point when one joint moves)")
    for joint_name, angle, lk, point, axis, sign, meaning in SIGN_CHECKS:
        before = point_world(model, {}, lk, point)
        after = point_world(model, {joint_name: angle}, lk, point)
        moved = after[axis] - before[axis]
        require(moved * sign > 1e-3, "%s = %+.2f: %s (%s %+.3f m)" % (
            joint_name, angle, meaning, "xyz"[axis], moved))

    print("markers")
    markers = read_markers(MARKERS_PATH)
    required = ["pelvis", "torso", "neck", "head", "left_shoulder", "right_shoulder",
                "left_elbow", "right_elbow", "left_wrist", "right_wrist", "left_hand",
                "right_hand", "left_foot", "right_foot"]
    names = [m["name"] for m in markers]
    require(all(r in names for r in required), "required markers present (%d markers)"
            % len(markers))
    require(all(m.get("link") in links and len(m.get("position", [])) == 3 for m in markers),
            "every marker names a link and a 3-vector")
    poses = forward_kinematics(model, {}, stats["standing_z"])
    for m in markers:
        r, p = poses[m["link"]]
        w = add3(p, mat_vec(r, m["position"]))
        if m["name"] in ("left_foot", "right_foot"):
            require(abs(w[2]) < 1e-9, "%s at the sole (z = %.4f)" % (m["name"], w[2]))
    for name in ("head", "left_shoulder", "left_hand", "left_foot"):
        m = markers[names.index(name)]
        r, p = poses[m["link"]]
        w = add3(p, mat_vec(r, m["position"]))
        print("  %-14s standing at (%.3f, %.3f, %.3f) m" % (name, w[0], w[1], w[2]))

    print("generated files")
    urdf, markers_out, readme = generate_texts()
    for path, text in ((URDF_PATH, urdf), (MARKERS_PATH, markers_out), (README_PATH, readme)):
        with open(path) as f:
            require(f.read() == text, "%s matches the generator" % os.path.basename(path))

    print("RESULT: %s" % ("PASS" if not failures else "FAIL (%d)" % len(failures)))
    return 0 if not failures else 1


# --------------------------------------------------------------------------------------------
# Main
# --------------------------------------------------------------------------------------------


def generate_texts():
    """(urdf, markers, readme) texts; the README numbers come from the generated URDF."""
    urdf = urdf_text(build_model())
    markers = build_markers()
    model = read_urdf(urdf)
    return urdf, markers_text(markers), readme_text(model, analyse(model), markers)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--check", action="store_true",
                        help="check the written files instead of rewriting them")
    args = parser.parse_args()
    if args.check:
        return run_check()
    urdf, markers, readme = generate_texts()
    for path, text in ((URDF_PATH, urdf), (MARKERS_PATH, markers), (README_PATH, readme)):
        with open(path, "w") as f:
            f.write(text)
        print("wrote %s" % path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
