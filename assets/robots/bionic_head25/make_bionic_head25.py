#!/usr/bin/env python3
"""Generator for the Rehearse bionic_head25 robot description.

    python3 make_bionic_head25.py          rewrites bionic_head25.urdf, servos.yaml,
                                           templates.yaml, README.md and the example take
                                           examples/talking_livelinkface.csv
    python3 make_bionic_head25.py --check  re-reads the written files and checks that they
                                           agree with each other

All dimensions, the servo table and the motion templates live in this file so that the URDF,
the servo spec, the templates and the README stay consistent. Output is deterministic.
Standard library only.
"""

import argparse
import math
import os
import sys
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
ROBOT = "bionic_head25"
URDF_PATH = os.path.join(HERE, ROBOT + ".urdf")
SERVOS_PATH = os.path.join(HERE, "servos.yaml")
TEMPLATES_PATH = os.path.join(HERE, "templates.yaml")
README_PATH = os.path.join(HERE, "README.md")
DEG = math.pi / 180.0

SKIN = (0.93, 0.78, 0.68, 1.0)
LIP = (0.72, 0.30, 0.32, 1.0)
BROW = (0.25, 0.17, 0.12, 1.0)
WHITE = (0.96, 0.96, 0.94, 1.0)
IRIS = (0.20, 0.35, 0.55, 1.0)
PUPIL = (0.03, 0.03, 0.03, 1.0)
METAL = (0.45, 0.47, 0.50, 1.0)

# Head frame (the neck roll link): origin on the neck axis at the base of the skull, x forward
# (out of the face), y to the head's left, z up. Every link frame is parallel to it at q = 0.
SKULL_C = (0.0, 0.0, 0.13)
SKULL_R = 0.09
EYE_X, EYE_Y, EYE_Z = 0.082, 0.032, 0.14
EYE_R = 0.012
LID_R = 0.0145  # radius of the lid shells' collision strips around the eye centre
# Eyelid edges, as elevation (deg) of the lid edge seen from the eye centre, at q = 0: closed.
LID_CLOSED_ELEV = -15.0
JAW_PIVOT = (0.0, 0.0, 0.085)
NECK_YAW_Z = -0.06  # neck base (fixed) to the yaw joint
NECK_PITCH_Z = 0.03
NECK_ROLL_Z = 0.03

# The 25 servos: id, joint, type, axis, parent, origin (in the parent link frame), range,
# neutral, direction, PWM µs at range[0] and range[1], velocity and effort limits, what it does.
# Revolute ranges in rad, prismatic in m.
SERVOS = [
    (0, "neck_yaw_joint", "revolute", (0, 0, 1), "neck_base_link", (0, 0, NECK_YAW_Z),
     (-0.6, 0.6), 0.0, 1, (1100, 1900), 3.0, 2.0, "turns the head (+: to its left)"),
    (1, "neck_pitch_joint", "revolute", (0, 1, 0), "neck_yaw_link", (0, 0, NECK_PITCH_Z),
     (-0.35, 0.35), 0.0, 1, (1200, 1800), 3.0, 2.0, "nods the head (+: chin down)"),
    (2, "neck_roll_joint", "revolute", (1, 0, 0), "neck_pitch_link", (0, 0, NECK_ROLL_Z),
     (-0.3, 0.3), 0.0, 1, (1250, 1750), 3.0, 2.0,
     "tilts the head (+: toward its right shoulder)"),
    (3, "eye_pitch_joint", "revolute", (0, 1, 0), "head_link", (EYE_X, 0, EYE_Z),
     (-0.35, 0.35), 0.0, 1, (1200, 1800), 10.0, 0.2, "both eyes up/down (+: down)"),
    (4, "left_eye_yaw_joint", "revolute", (0, 0, 1), "eye_carriage_link", (0, EYE_Y, 0),
     (-0.5, 0.5), 0.0, 1, (1150, 1850), 10.0, 0.2, "left eye sideways (+: to the left)"),
    (5, "right_eye_yaw_joint", "revolute", (0, 0, 1), "eye_carriage_link", (0, -EYE_Y, 0),
     (-0.5, 0.5), 0.0, -1, (1150, 1850), 10.0, 0.2, "right eye sideways (+: to the left)"),
    (6, "left_upper_lid_joint", "revolute", (0, -1, 0), "head_link", (EYE_X, EYE_Y, EYE_Z),
     (0.0, 80 * DEG), 50 * DEG, 1, (1000, 2000), 10.0, 0.2,
     "left upper lid shell (0: closed, +: opens)"),
    (7, "right_upper_lid_joint", "revolute", (0, -1, 0), "head_link", (EYE_X, -EYE_Y, EYE_Z),
     (0.0, 80 * DEG), 50 * DEG, -1, (1000, 2000), 10.0, 0.2,
     "right upper lid shell (0: closed, +: opens)"),
    (8, "left_lower_lid_joint", "revolute", (0, 1, 0), "head_link", (EYE_X, EYE_Y, EYE_Z),
     (0.0, 50 * DEG), 30 * DEG, 1, (1000, 2000), 10.0, 0.2,
     "left lower lid shell (0: closed, +: opens)"),
    (9, "right_lower_lid_joint", "revolute", (0, 1, 0), "head_link", (EYE_X, -EYE_Y, EYE_Z),
     (0.0, 50 * DEG), 30 * DEG, -1, (1000, 2000), 10.0, 0.2,
     "right lower lid shell (0: closed, +: opens)"),
    (10, "left_inner_brow_joint", "prismatic", (0, 0, 1), "head_link", (0.083, 0.016, 0.158),
     (-0.0025, 0.0025), 0.0, 1, (1100, 1900), 0.1, 10.0, "left inner brow linkage (+: up)"),
    (11, "right_inner_brow_joint", "prismatic", (0, 0, 1), "head_link", (0.083, -0.016, 0.158),
     (-0.0025, 0.0025), 0.0, -1, (1100, 1900), 0.1, 10.0, "right inner brow linkage (+: up)"),
    (12, "left_outer_brow_joint", "prismatic", (0, 0, 1), "head_link", (0.077, 0.044, 0.156),
     (-0.001, 0.004), 0.0, 1, (1100, 1900), 0.1, 10.0, "left outer brow linkage (+: up)"),
    (13, "right_outer_brow_joint", "prismatic", (0, 0, 1), "head_link", (0.077, -0.044, 0.156),
     (-0.001, 0.004), 0.0, -1, (1100, 1900), 0.1, 10.0, "right outer brow linkage (+: up)"),
    (14, "left_cheek_joint", "prismatic", (0, 0, 1), "head_link", (0.072, 0.045, 0.100),
     (0.0, 0.005), 0.0, 1, (1000, 2000), 0.1, 10.0, "left cheek linkage (+: up)"),
    (15, "right_cheek_joint", "prismatic", (0, 0, 1), "head_link", (0.072, -0.045, 0.100),
     (0.0, 0.005), 0.0, -1, (1000, 2000), 0.1, 10.0, "right cheek linkage (+: up)"),
    (16, "jaw_joint", "revolute", (0, 1, 0), "head_link", JAW_PIVOT,
     (0.0, 0.35), 0.0, 1, (1000, 1700), 6.0, 1.0, "jaw (0: closed, +: opens)"),
    (17, "left_lip_corner_vertical_joint", "prismatic", (0, 0, 1), "head_link",
     (0.080, 0.026, 0.074), (-0.004, 0.004), 0.0, 1, (1100, 1900), 0.1, 10.0,
     "left lip corner up/down (+: up)"),
    (18, "right_lip_corner_vertical_joint", "prismatic", (0, 0, 1), "head_link",
     (0.080, -0.026, 0.074), (-0.004, 0.004), 0.0, -1, (1100, 1900), 0.1, 10.0,
     "right lip corner up/down (+: up)"),
    (19, "left_lip_corner_horizontal_joint", "prismatic", (0, 1, 0),
     "left_lip_corner_vertical_link", (0, 0, 0), (-0.004, 0.004), 0.0, 1, (1100, 1900), 0.1,
     10.0, "left lip corner in/out (+: out, to the left)"),
    (20, "right_lip_corner_horizontal_joint", "prismatic", (0, -1, 0),
     "right_lip_corner_vertical_link", (0, 0, 0), (-0.004, 0.004), 0.0, -1, (1100, 1900), 0.1,
     10.0, "right lip corner in/out (+: out, to the right)"),
    (21, "left_upper_lip_joint", "prismatic", (0, 0, 1), "head_link", (0.086, 0.010, 0.080),
     (-0.001, 0.004), 0.0, 1, (1100, 1900), 0.1, 10.0, "left half of the upper lip (+: up)"),
    (22, "right_upper_lip_joint", "prismatic", (0, 0, 1), "head_link", (0.086, -0.010, 0.080),
     (-0.001, 0.004), 0.0, -1, (1100, 1900), 0.1, 10.0, "right half of the upper lip (+: up)"),
    (23, "left_lower_lip_joint", "prismatic", (0, 0, 1), "jaw_link", (0.086, 0.010, -0.018),
     (-0.004, 0.001), 0.0, 1, (1100, 1900), 0.1, 10.0, "left half of the lower lip (+: up)"),
    (24, "right_lower_lip_joint", "prismatic", (0, 0, 1), "jaw_link", (0.086, -0.010, -0.018),
     (-0.004, 0.001), 0.0, -1, (1100, 1900), 0.1, 10.0, "right half of the lower lip (+: up)"),
]

# Motion templates, one per servo: the ARKit blendshape weights (and head angles, rad) the face
# shows when that servo alone moves from neutral to the end `at` of its range; `opposite` is
# the pose at the other end, for servos that move both ways. A blendshape named in a servo's
# main pose is named by no other servo's template, so each template drives exactly its servo.
TEMPLATES = {
    "neck_yaw_joint": ("upper", "turn the head to the left", {"headYaw": 0.6}, None),
    "neck_pitch_joint": ("upper", "nod the head down", {"headPitch": 0.35}, None),
    "neck_roll_joint": ("upper", "tilt the head toward the right shoulder", {"headRoll": 0.3},
                        None),
    "eye_pitch_joint": ("upper", "look down", {"eyeLookDownLeft": 1.0, "eyeLookDownRight": 1.0},
                        ("look up", {"eyeLookUpLeft": 1.0, "eyeLookUpRight": 1.0})),
    "left_eye_yaw_joint": ("upper", "left eye looks out (to the left)", {"eyeLookOutLeft": 1.0},
                           ("left eye looks in (to the right)", {"eyeLookInLeft": 1.0})),
    "right_eye_yaw_joint": ("lower", "right eye looks out (to the right)",
                            {"eyeLookOutRight": 1.0},
                            ("right eye looks in (to the left)", {"eyeLookInRight": 1.0})),
    "left_upper_lid_joint": ("lower", "close the left upper lid (blink)", {"eyeBlinkLeft": 1.0},
                             ("open the left eye wide", {"eyeWideLeft": 1.0})),
    "right_upper_lid_joint": ("lower", "close the right upper lid (blink)",
                              {"eyeBlinkRight": 1.0},
                              ("open the right eye wide", {"eyeWideRight": 1.0})),
    "left_lower_lid_joint": ("lower", "raise the left lower lid (squint)",
                             {"eyeSquintLeft": 1.0}, None),
    "right_lower_lid_joint": ("lower", "raise the right lower lid (squint)",
                              {"eyeSquintRight": 1.0}, None),
    "left_inner_brow_joint": ("lower", "lower and knit the left inner brow",
                              {"browDownLeft": 1.0},
                              ("raise the inner brows", {"browInnerUp": 1.0})),
    "right_inner_brow_joint": ("lower", "lower and knit the right inner brow",
                               {"browDownRight": 1.0},
                               ("raise the inner brows", {"browInnerUp": 1.0})),
    "left_outer_brow_joint": ("upper", "raise the left outer brow", {"browOuterUpLeft": 1.0},
                              None),
    "right_outer_brow_joint": ("upper", "raise the right outer brow", {"browOuterUpRight": 1.0},
                               None),
    "left_cheek_joint": ("upper", "raise the left cheek", {"cheekSquintLeft": 1.0}, None),
    "right_cheek_joint": ("upper", "raise the right cheek", {"cheekSquintRight": 1.0}, None),
    "jaw_joint": ("upper", "open the jaw", {"jawOpen": 1.0}, None),
    "left_lip_corner_vertical_joint": ("upper", "raise the left lip corner (smile)",
                                       {"mouthSmileLeft": 1.0},
                                       ("lower the left lip corner (frown)",
                                        {"mouthFrownLeft": 1.0})),
    "right_lip_corner_vertical_joint": ("upper", "raise the right lip corner (smile)",
                                        {"mouthSmileRight": 1.0},
                                        ("lower the right lip corner (frown)",
                                         {"mouthFrownRight": 1.0})),
    "left_lip_corner_horizontal_joint": ("upper", "stretch the left lip corner outward",
                                         {"mouthStretchLeft": 1.0},
                                         ("pull the lip corners in (pucker)",
                                          {"mouthPucker": 1.0})),
    "right_lip_corner_horizontal_joint": ("upper", "stretch the right lip corner outward",
                                          {"mouthStretchRight": 1.0},
                                          ("pull the lip corners in (pucker)",
                                           {"mouthPucker": 1.0})),
    "left_upper_lip_joint": ("upper", "raise the left upper lip", {"mouthUpperUpLeft": 1.0},
                             None),
    "right_upper_lip_joint": ("upper", "raise the right upper lip", {"mouthUpperUpRight": 1.0},
                              None),
    "left_lower_lip_joint": ("lower", "lower the left lower lip", {"mouthLowerDownLeft": 1.0},
                             None),
    "right_lower_lip_joint": ("lower", "lower the right lower lip",
                              {"mouthLowerDownRight": 1.0}, None),
}

# Calibration pairs: further blendshapes an animator matched on the head (servo positions in
# joint units; servos not named stay at neutral). They add weights, never a servo's own
# template pose, so the templates above still drive exactly their servos.
CALIBRATION = [
    ({"noseSneerLeft": 1.0}, {"left_upper_lip_joint": 0.002, "left_cheek_joint": 0.0015}),
    ({"noseSneerRight": 1.0}, {"right_upper_lip_joint": 0.002, "right_cheek_joint": 0.0015}),
    ({"mouthFunnel": 1.0}, {"left_lip_corner_horizontal_joint": -0.002,
                            "right_lip_corner_horizontal_joint": -0.002,
                            "jaw_joint": 0.08}),
    ({"mouthShrugUpper": 1.0}, {"left_upper_lip_joint": 0.0015,
                                "right_upper_lip_joint": 0.0015}),
    ({"mouthRollLower": 1.0}, {"left_lower_lip_joint": 0.001, "right_lower_lip_joint": 0.001}),
    ({"mouthDimpleLeft": 1.0}, {"left_lip_corner_horizontal_joint": 0.0015}),
    ({"mouthDimpleRight": 1.0}, {"right_lip_corner_horizontal_joint": 0.0015}),
]

# Mirrored servos whose normalised coordinates agree on a symmetric face. The eye yaws are not
# among them: a symmetric face has the eyes looking straight ahead or converging, and a glance to
# the side moves them opposite ways in this coordinate (out for one eye is in for the other).
SYMMETRIC_PAIRS = [
    ("left_upper_lid_joint", "right_upper_lid_joint"),
    ("left_lower_lid_joint", "right_lower_lid_joint"),
    ("left_inner_brow_joint", "right_inner_brow_joint"),
    ("left_outer_brow_joint", "right_outer_brow_joint"),
    ("left_cheek_joint", "right_cheek_joint"),
    ("left_lip_corner_vertical_joint", "right_lip_corner_vertical_joint"),
    ("left_lip_corner_horizontal_joint", "right_lip_corner_horizontal_joint"),
    ("left_upper_lip_joint", "right_upper_lip_joint"),
    ("left_lower_lip_joint", "right_lower_lip_joint"),
]


def fmt(v):
    s = "%.6g" % v
    return "0" if s == "-0" else s


def vec(v):
    return " ".join(fmt(x) for x in v)


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


class Link:
    def __init__(self, name, mass, solid, comment):
        self.name, self.mass, self.solid, self.comment = name, mass, solid, comment
        self.visuals, self.collisions = [], []


def inertia(mass, solid):
    kind = solid[0]
    if kind == "sphere":
        i = 0.4 * mass * solid[1] ** 2
        return (i, i, i)
    if kind == "box":
        x, y, z = solid[1]
        return (mass * (y * y + z * z) / 12, mass * (x * x + z * z) / 12,
                mass * (x * x + y * y) / 12)
    r, length = solid[1], solid[2]  # cylinder along z
    ixx = mass * (3 * r * r + length * length) / 12
    return (ixx, ixx, 0.5 * mass * r * r)


def shape_xml(shape):
    kind = shape[0]
    if kind == "sphere":
        return '<sphere radius="%s"/>' % fmt(shape[1])
    if kind == "box":
        return '<box size="%s"/>' % vec(shape[1])
    return '<cylinder radius="%s" length="%s"/>' % (fmt(shape[1]), fmt(shape[2]))


def lid_strip(upper, edge_elev_deg):
    """Collision strip of a lid shell just past its edge, at radius LID_R around the eye."""
    e = (edge_elev_deg + (6.0 if upper else -6.0)) * DEG
    # Strip centre in the lid frame (its origin is the eye centre), tangent to the sphere.
    xyz = (LID_R * math.cos(e), 0.0, LID_R * math.sin(e))
    pitch = -e  # rotate the box's x axis onto the radial direction
    return xyz, (0.0, pitch, 0.0)


def build():
    links, joints = [], []

    def add(link):
        links.append(link)
        return link

    # World: the head is bolted to a table or torso (fixed base).
    links.append(Link("world", 0.0, None, "fixed base: the mounting the neck is bolted to"))
    base = add(Link("neck_base_link", 0.6, ("cylinder", 0.04, 0.04), "neck base plate"))
    base.visuals.append(("cylinder", 0.045, 0.04, (0, 0, -0.08), (0, 0, 0), METAL))
    base.collisions.append(("cylinder", 0.045, 0.04, (0, 0, -0.08), (0, 0, 0)))
    joints.append(("neck_mount_joint", "fixed", None, "world", "neck_base_link", (0, 0, 0.1),
                   None))
    yaw = add(Link("neck_yaw_link", 0.2, ("cylinder", 0.03, 0.03), "neck yaw stage"))
    yaw.visuals.append(("cylinder", 0.032, 0.03, (0, 0, 0.015), (0, 0, 0), METAL))
    pitch = add(Link("neck_pitch_link", 0.15, ("sphere", 0.02), "neck pitch stage"))
    pitch.visuals.append(("sphere", 0.022, None, (0, 0, 0.0), (0, 0, 0), METAL))
    head = add(Link("head_link", 1.6, ("sphere", SKULL_R), "skull, face shell and servo bay"))
    head.visuals.append(("sphere", SKULL_R, None, SKULL_C, (0, 0, 0), SKIN))
    head.visuals.append(("cylinder", 0.032, 0.05, (0.0, 0, 0.01), (0, 0, 0), SKIN))  # neck
    head.visuals.append(("box", (0.018, 0.016, 0.03), (0.092, 0, 0.113), (0, -0.35, 0), SKIN))
    head.visuals.append(("sphere", 0.008, None, (0.096, 0, 0.100), (0, 0, 0), SKIN))  # nose tip
    for side in (1, -1):
        head.visuals.append(("box", (0.015, 0.01, 0.03), (0.0, side * 0.09, 0.125), (0, 0, 0),
                             SKIN))  # ears
    head.collisions.append(("sphere", SKULL_R, None, SKULL_C, (0, 0, 0)))

    carriage = add(Link("eye_carriage_link", 0.02, ("box", (0.01, 0.07, 0.01)),
                        "bar carrying both eyes (pitch)"))
    for side, name in ((1, "left"), (-1, "right")):
        eye = add(Link(name + "_eye_link", 0.01, ("sphere", EYE_R), name + " eyeball"))
        eye.visuals.append(("sphere", EYE_R, None, (0, 0, 0), (0, 0, 0), WHITE))
        eye.visuals.append(("cylinder", 0.0055, 0.002, (EYE_R - 0.0006, 0, 0), (0, math.pi / 2, 0),
                            IRIS))
        eye.visuals.append(("cylinder", 0.0025, 0.0022, (EYE_R - 0.0003, 0, 0),
                            (0, math.pi / 2, 0), PUPIL))
        eye.collisions.append(("sphere", EYE_R, None, (0, 0, 0), (0, 0, 0)))
    for side, name in ((1, "left"), (-1, "right")):
        for upper in (True, False):
            lname = "%s_%s_lid_link" % (name, "upper" if upper else "lower")
            lid = add(Link(lname, 0.005, ("sphere", 0.013), name + " lid shell"))
            # Visual: a skin sphere slightly larger than the eye, offset from the eye centre so
            # that it covers the eye above (upper) or below (lower) the lid edge at q = 0.
            r_lid = EYE_R + 0.0005
            edge_from_axis = (90.0 + LID_CLOSED_ELEV) if upper else (90.0 - LID_CLOSED_ELEV)
            cos_a = math.cos(edge_from_axis * DEG)
            # Solve r^2 + c^2 - R^2 = 2 r c cos_a for the offset c.
            b = -2 * EYE_R * cos_a
            c = (-b + math.sqrt(b * b - 4 * (EYE_R ** 2 - r_lid ** 2))) / 2
            lid.visuals.append(("sphere", r_lid, None, (0, 0, c if upper else -c), (0, 0, 0),
                                SKIN))
            xyz, rpy = lid_strip(upper, LID_CLOSED_ELEV)
            lid.collisions.append(("box", (0.002, 0.016, 0.0025), xyz, rpy))
    for side, name in ((1, "left"), (-1, "right")):
        for part in ("inner", "outer"):
            brow = add(Link("%s_%s_brow_link" % (name, part), 0.004, ("box", (0.006, 0.022, 0.004)),
                            "%s %s eyebrow" % (name, part)))
            brow.visuals.append(("box", (0.006, 0.024, 0.004), (0, 0, 0),
                                 (side * (0.12 if part == "inner" else -0.25), 0, 0), BROW))
            brow.collisions.append(("box", (0.006, 0.022, 0.004), (0, 0, 0), (0, 0, 0)))
    for side, name in ((1, "left"), (-1, "right")):
        cheek = add(Link(name + "_cheek_link", 0.01, ("sphere", 0.014), name + " cheek pad"))
        cheek.visuals.append(("sphere", 0.0135, None, (0, 0, 0), (0, 0, 0), SKIN))
        cheek.collisions.append(("sphere", 0.012, None, (0, 0, 0), (0, 0, 0)))
    jaw = add(Link("jaw_link", 0.25, ("box", (0.05, 0.07, 0.025)), "jaw and chin"))
    jaw.visuals.append(("box", (0.05, 0.072, 0.026), (0.058, 0, -0.036), (0, 0, 0), SKIN))
    jaw.visuals.append(("sphere", 0.013, None, (0.074, 0, -0.042), (0, 0, 0), SKIN))  # chin
    jaw.collisions.append(("box", (0.05, 0.07, 0.025), (0.058, 0, -0.036), (0, 0, 0)))
    for side, name in ((1, "left"), (-1, "right")):
        v = add(Link(name + "_lip_corner_vertical_link", 0.003, ("sphere", 0.004),
                     name + " lip corner carriage (vertical slide)"))
        del v
        corner = add(Link(name + "_lip_corner_link", 0.003, ("sphere", 0.004),
                          name + " lip corner"))
        corner.visuals.append(("sphere", 0.0045, None, (0, 0, 0), (0, 0, 0), LIP))
        corner.collisions.append(("sphere", 0.003, None, (0, 0, 0), (0, 0, 0)))
    for side, name in ((1, "left"), (-1, "right")):
        for part in ("upper", "lower"):
            lip = add(Link("%s_%s_lip_link" % (name, part), 0.004, ("box", (0.008, 0.018, 0.005)),
                           "%s half of the %s lip" % (name, part)))
            lip.visuals.append(("box", (0.009, 0.02, 0.006), (0, side * 0.0005, 0), (0, 0, 0),
                                LIP))
            lip.collisions.append(("box", (0.008, 0.014, 0.005), (0, -side * 0.001, 0),
                                   (0, 0, 0)))

    child_of = {
        "neck_yaw_joint": "neck_yaw_link", "neck_pitch_joint": "neck_pitch_link",
        "neck_roll_joint": "head_link", "eye_pitch_joint": "eye_carriage_link",
        "left_eye_yaw_joint": "left_eye_link", "right_eye_yaw_joint": "right_eye_link",
        "jaw_joint": "jaw_link",
    }
    for s in SERVOS:
        sid, jname, jtype, axis, parent, origin, rng, neutral = s[:8]
        velocity, effort = s[10], s[11]
        if jname in child_of:
            child = child_of[jname]
        elif "lip_corner_vertical" in jname:
            child = jname.replace("_joint", "_link")
        elif "lip_corner_horizontal" in jname:
            child = jname.replace("_horizontal_joint", "_link")
        else:
            child = jname.replace("_joint", "_link")
        over = 0.05 if jtype == "revolute" else 0.0005
        joints.append((jname, jtype, axis, parent, child, origin,
                       (rng[0] - over, rng[1] + over, velocity, effort)))
    return links, joints


def split_shape(entry):
    """(shape, rest) of a visual or collision entry: boxes carry no third shape field."""
    kind = entry[0]
    if kind == "box":
        return (kind, entry[1]), entry[2:]
    if kind == "sphere":
        return (kind, entry[1]), entry[3:]
    return (kind, entry[1], entry[2]), entry[3:]


def link_xml(link):
    out = ["  <!-- %s -->" % link.comment, '  <link name="%s">' % link.name]
    if link.mass > 0:
        ixx, iyy, izz = inertia(link.mass, link.solid)
        com = (0, 0, 0)
        if link.name == "head_link":
            com = SKULL_C
        out += ["    <inertial>",
                '      <origin xyz="%s" rpy="0 0 0"/>' % vec(com),
                '      <mass value="%s"/>' % fmt(link.mass),
                '      <inertia ixx="%s" ixy="0" ixz="0" iyy="%s" iyz="0" izz="%s"/>'
                % (fmt(ixx), fmt(iyy), fmt(izz)),
                "    </inertial>"]
    for i, v in enumerate(link.visuals):
        shape, (xyz, rpy, rgba) = split_shape(v)
        out += ["    <visual>",
                '      <origin xyz="%s" rpy="%s"/>' % (vec(xyz), vec(rpy)),
                "      <geometry>%s</geometry>" % shape_xml(shape),
                '      <material name="%s_%d"><color rgba="%s"/></material>'
                % (link.name, i, vec(rgba)),
                "    </visual>"]
    for c in link.collisions:
        shape, (xyz, rpy) = split_shape(c)
        out += ["    <collision>",
                '      <origin xyz="%s" rpy="%s"/>' % (vec(xyz), vec(rpy)),
                "      <geometry>%s</geometry>" % shape_xml(shape),
                "    </collision>"]
    out.append("  </link>")
    return out


def write_urdf(links, joints):
    out = ['<?xml version="1.0"?>',
           "<!-- GENERATED by make_bionic_head25.py: edit the generator and rerun it. -->",
           "<!-- A fixed-base bionic head: 25 servo joints (see README.md). Root link 'world'",
           "     is the mounting; frames: x out of the face, y to the head's left, z up. -->",
           '<robot name="%s">' % ROBOT]
    for link in links:
        out += link_xml(link)
    for name, jtype, axis, parent, child, origin, limits in joints:
        out.append('  <joint name="%s" type="%s">' % (name, jtype))
        out.append('    <parent link="%s"/>' % parent)
        out.append('    <child link="%s"/>' % child)
        out.append('    <origin xyz="%s" rpy="0 0 0"/>' % vec(origin))
        if jtype != "fixed":
            out.append('    <axis xyz="%s"/>' % vec(axis))
            out.append('    <limit lower="%s" upper="%s" velocity="%s" effort="%s"/>'
                       % (fmt(limits[0]), fmt(limits[1]), fmt(limits[2]), fmt(limits[3])))
        out.append("  </joint>")
    out.append("</robot>")
    return "\n".join(out) + "\n"


def write_servos():
    out = ["# GENERATED by make_bionic_head25.py: edit the generator and rerun it.",
           "# The 25 servos of bionic_head25, one per board channel (id 0..24).",
           "#   joint:     URDF joint the servo drives",
           "#   range:     commanded travel [lower, upper] in joint units (rad or m), inside the",
           "#              URDF limits (which add the mechanical over-travel)",
           "#   neutral:   rest position (joint units); the face at rest shows every servo here",
           "#   direction: +1 when the pulse grows with the displacement, -1 when reversed",
           "#              (mirror-mounted servos on the head's right side)",
           "#   pwm_us:    pulse width (microseconds) at range[0] and range[1] for direction +1;",
           "#              swapped for direction -1",
           "servos:"]
    for s in SERVOS:
        sid, jname, jtype, axis, parent, origin, rng, neutral, direction, pwm = s[:10]
        out += ["  - id: %d" % sid,
                "    joint: %s" % jname,
                "    range: [%s, %s]" % (fmt(rng[0]), fmt(rng[1])),
                "    neutral: %s" % fmt(neutral),
                "    direction: %d" % direction,
                "    pwm_us: [%d, %d]" % pwm,
                "    description: \"%s\"" % s[12]]
    return "\n".join(out) + "\n"


def weights_yaml(weights):
    return "{" + ", ".join("%s: %s" % (k, fmt(v)) for k, v in weights.items()) + "}"


def write_templates():
    out = ["# GENERATED by make_bionic_head25.py: edit the generator and rerun it.",
           "# Motion templates of bionic_head25, one per servo: the ARKit blendshape weights",
           "# (0..1; head angles headYaw/headPitch/headRoll in rad) the face shows when that",
           "# servo alone moves from neutral to the end `at` of its range (lower = range[0],",
           "# upper = range[1]). `opposite` is the pose at the other end, for servos that move",
           "# both ways. The weight matrix W is fitted to these poses and the calibration pairs.",
           "templates:"]
    for s in SERVOS:
        jname = s[1]
        at, action, weights, opposite = TEMPLATES[jname]
        out += ["  - servo: %d" % s[0],
                "    joint: %s" % jname,
                "    action: \"%s\"" % action,
                "    at: %s" % at,
                "    blendshapes: %s" % weights_yaml(weights)]
        if opposite:
            out += ["    opposite:",
                    "      action: \"%s\"" % opposite[0],
                    "      blendshapes: %s" % weights_yaml(opposite[1])]
    out.append("# Servo pairs mirrored left/right: where the requested face is symmetric the")
    out.append("# solver keeps them symmetric.")
    out.append("symmetric_pairs:")
    for a, b in SYMMETRIC_PAIRS:
        out.append("  - [%s, %s]" % (a, b))
    out.append("# Calibration pairs: more blendshapes matched on the head (servo positions in")
    out.append("# joint units; servos not named stay at neutral).")
    out.append("calibration:")
    for weights, servos in CALIBRATION:
        out += ["  - blendshapes: %s" % weights_yaml(weights),
                "    servos: %s" % weights_yaml(servos)]
    return "\n".join(out) + "\n"


def write_readme(links, joints):
    rows = []
    for s in SERVOS:
        sid, jname, jtype, axis, parent, origin, rng, neutral, direction, pwm = s[:10]
        if jtype == "revolute":
            r = "%.3f … %.3f rad (%.0f° … %.0f°)" % (rng[0], rng[1], rng[0] / DEG, rng[1] / DEG)
            n = "%.3f rad" % neutral
        else:
            r = "%.1f … %.1f mm" % (rng[0] * 1000, rng[1] * 1000)
            n = "%.1f mm" % (neutral * 1000)
        lo, hi = pwm if direction > 0 else (pwm[1], pwm[0])
        at, action, weights, opposite = TEMPLATES[jname]
        tmpl = "%s: %s" % (at, ", ".join(weights))
        if opposite:
            tmpl += "; other end: " + ", ".join(opposite[1])
        rows.append("| %d | `%s` | %s | %s | %s | %+d | %d → %d | %s | %s |" % (
            sid, jname, jtype, r, n, direction, lo, hi, s[12], tmpl))
    moving = sum(1 for l in links if l.mass > 0)
    mass = sum(l.mass for l in links)
    return """# bionic_head25 — Rehearse's 25-servo bionic face head

<!-- GENERATED by make_bionic_head25.py: edit the generator and rerun it, not this file. -->

A soft-skinned bionic head on a 3-DoF neck, after the platform of the speech2head paper: 25
servos drive the neck, the eyes, hemispherical eyelid shells (upper lids travel 80°, lower lids
50°, the paper's 50°–80° opening range), eyebrow and cheek linkages (≤ 5 mm), the jaw and the
lips; left and right lids, brows, cheeks and lips are independent. Files:

| file | what |
|---|---|
| `bionic_head25.urdf` | the robot: %d links (%d with mass, %.2f kg), 25 servo joints, primitive visuals and collision shapes |
| `servos.yaml` | the servo spec: board channel, joint, commanded range, neutral, direction, PWM µs |
| `templates.yaml` | one motion template per servo (the ARKit weights it realises), mirrored pairs, calibration pairs |
| `examples/talking_livelinkface.csv` | a 4-s, 60-fps speaking face as Live Link Face writes it (syllables, two blinks, a growing smile, raised brows, head motion) |
| `make_bionic_head25.py` | generator of all these files; `--check` cross-checks the URDF, the servo table and the templates |

Try it: `rehearse face examples/talking_livelinkface.csv -o servos.csv`, then
`rehearse validate --robot bionic_head25.urdf servos.csv` (paths relative to this folder).

The head is a **fixed-base** robot: its root link is `world` (the mounting) and
`neck_mount_joint` bolts the neck base to it. `rehearse validate` recognises a fixed base and
runs the checks that apply (joint position, velocity, acceleration, self-collision) and skips
ground, balance and the floating-base physics replay.

Frames: x out of the face, y to the head's left, z up; every link frame is parallel to the
head frame at q = 0. The servo range is the commanded travel; the URDF limits add the
mechanical over-travel (0.05 rad, 0.5 mm) so a servo at the end of its range is still inside
the joint-position check. PWM: the pulse at range[0] → range[1], as the board sends it
(`direction` −1 swaps the ends of `pwm_us`: the right-hand servos are mounted mirror-image).

## The 25 servos

| id | joint | type | range | neutral | dir | PWM µs (range[0] → range[1]) | moves | template (end: blendshapes) |
|---|---|---|---|---|---|---|---|---|
%s

ARKit blendshapes with no servo and no calibration pair (the mechanism cannot show them; the
mapping reports them in the round-trip error): cheekPuff, jawForward, jawLeft, jawRight,
mouthClose, mouthLeft, mouthRight, mouthRollUpper, mouthShrugLower, mouthPressLeft,
mouthPressRight, tongueOut.
""" % (len(links), moving, mass, "\n".join(rows))


ARKIT = [
    "eyeBlinkLeft", "eyeLookDownLeft", "eyeLookInLeft", "eyeLookOutLeft", "eyeLookUpLeft",
    "eyeSquintLeft", "eyeWideLeft", "eyeBlinkRight", "eyeLookDownRight", "eyeLookInRight",
    "eyeLookOutRight", "eyeLookUpRight", "eyeSquintRight", "eyeWideRight", "jawForward",
    "jawRight", "jawLeft", "jawOpen", "mouthClose", "mouthFunnel", "mouthPucker", "mouthRight",
    "mouthLeft", "mouthSmileLeft", "mouthSmileRight", "mouthFrownLeft", "mouthFrownRight",
    "mouthDimpleLeft", "mouthDimpleRight", "mouthStretchLeft", "mouthStretchRight",
    "mouthRollLower", "mouthRollUpper", "mouthShrugLower", "mouthShrugUpper", "mouthPressLeft",
    "mouthPressRight", "mouthLowerDownLeft", "mouthLowerDownRight", "mouthUpperUpLeft",
    "mouthUpperUpRight", "browDownLeft", "browDownRight", "browInnerUp", "browOuterUpLeft",
    "browOuterUpRight", "cheekPuff", "cheekSquintLeft", "cheekSquintRight", "noseSneerLeft",
    "noseSneerRight", "tongueOut"]
EXAMPLE_PATH = os.path.join(HERE, "examples", "talking_livelinkface.csv")


def example_performance(fps=60, seconds=4.0):
    """A speaking face as Live Link Face writes it: syllables on the jaw and lips, two blinks,
    a smile that grows, raised brows on a stressed word, the head nodding and turning."""
    header = (["Timecode", "BlendShapeCount"] + [n[0].upper() + n[1:] for n in ARKIT] +
              ["HeadYaw", "HeadPitch", "HeadRoll", "LeftEyeYaw", "LeftEyePitch", "LeftEyeRoll",
               "RightEyeYaw", "RightEyePitch", "RightEyeRoll"])
    rows = [",".join(header)]
    frames = int(seconds * fps)
    for f in range(frames):
        t = f / fps
        v = dict.fromkeys(ARKIT, 0.0)
        syllable = max(0.0, math.sin(2 * math.pi * 3.1 * t)) * (0.6 + 0.3 * math.sin(1.3 * t))
        v["jawOpen"] = 0.55 * syllable
        v["mouthLowerDownLeft"] = v["mouthLowerDownRight"] = 0.35 * syllable
        v["mouthUpperUpLeft"] = v["mouthUpperUpRight"] = 0.2 * syllable
        v["mouthFunnel"] = 0.25 * max(0.0, math.sin(2 * math.pi * 1.1 * t + 1.0))
        v["mouthPucker"] = 0.2 * max(0.0, math.sin(2 * math.pi * 0.7 * t + 2.0))
        smile = min(1.0, t / seconds * 1.2) * 0.6
        v["mouthSmileLeft"], v["mouthSmileRight"] = smile, smile * 0.9
        v["cheekSquintLeft"], v["cheekSquintRight"] = 0.5 * smile, 0.45 * smile
        for centre in (1.1, 3.0):
            blink = math.exp(-((t - centre) / 0.06) ** 2)
            v["eyeBlinkLeft"] = max(v["eyeBlinkLeft"], blink)
            v["eyeBlinkRight"] = max(v["eyeBlinkRight"], blink)
        brow = math.exp(-((t - 2.2) / 0.25) ** 2)
        v["browInnerUp"] = 0.7 * brow
        v["browOuterUpLeft"], v["browOuterUpRight"] = 0.5 * brow, 0.5 * brow
        v["eyeWideLeft"] = v["eyeWideRight"] = 0.3 * brow
        look = math.sin(2 * math.pi * 0.25 * t)
        v["eyeLookOutLeft"] = v["eyeLookInRight"] = 0.4 * max(0.0, look)
        v["eyeLookInLeft"] = v["eyeLookOutRight"] = 0.4 * max(0.0, -look)
        v["eyeLookDownLeft"] = v["eyeLookDownRight"] = 0.15 * syllable
        yaw = 0.15 * math.sin(2 * math.pi * 0.25 * t)
        pitch = 0.06 * math.sin(2 * math.pi * 0.8 * t)
        roll = 0.04 * math.sin(2 * math.pi * 0.3 * t)
        whole = int(t)
        frame_in_second = f - whole * fps
        timecode = "%02d:%02d:%02d:%06.3f" % (10, 30, whole, frame_in_second)
        cells = [timecode, "61"] + ["%.5f" % v[n] for n in ARKIT]
        cells += ["%.5f" % a for a in (yaw, pitch, roll, yaw * 2, 0.0, 0.0, yaw * 2, 0.0, 0.0)]
        rows.append(",".join(cells))
    return "\n".join(rows) + "\n"


def check():
    tree = ET.parse(URDF_PATH)
    joints = {j.get("name"): j for j in tree.getroot().findall("joint")}
    ok = True
    movable = [n for n, j in joints.items() if j.get("type") != "fixed"]
    if len(movable) != 25:
        print("expected 25 servo joints, found %d" % len(movable))
        ok = False
    for s in SERVOS:
        j = joints.get(s[1])
        if j is None:
            print("servo %d: joint %s missing from the URDF" % (s[0], s[1]))
            ok = False
            continue
        lim = j.find("limit")
        lo, hi = float(lim.get("lower")), float(lim.get("upper"))
        if not (lo < s[6][0] <= s[7] <= s[6][1] < hi):
            print("servo %d: range/neutral not strictly inside the URDF limits" % s[0])
            ok = False
    seen = {}
    for jname, (at, action, weights, opposite) in TEMPLATES.items():
        for k in weights:
            if k in seen:
                print("blendshape %s in the main pose of %s and of %s" % (k, seen[k], jname))
                ok = False
            seen[k] = jname
    for jname, (at, action, weights, opposite) in TEMPLATES.items():
        for k in (opposite[1] if opposite else {}):
            if k in seen:
                print("blendshape %s of %s's other end is %s's main pose" % (k, jname, seen[k]))
                ok = False
    for weights, servos in CALIBRATION:
        for k in weights:
            if k in seen:
                print("calibration blendshape %s is %s's main pose" % (k, seen[k]))
                ok = False
    print("ok" if ok else "FAILED")
    return 0 if ok else 1


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true")
    args = parser.parse_args()
    if args.check:
        sys.exit(check())
    links, joints = build()
    for path, text in ((URDF_PATH, write_urdf(links, joints)), (SERVOS_PATH, write_servos()),
                       (TEMPLATES_PATH, write_templates()),
                       (README_PATH, write_readme(links, joints)),
                       (EXAMPLE_PATH, example_performance())):
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
    sys.exit(check())


if __name__ == "__main__":
    main()
