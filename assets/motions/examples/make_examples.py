#!/usr/bin/env python3
"""Writes the bundled example motions for humanoid58 (python3, standard library only).

    python3 assets/motions/examples/make_examples.py

Each clip is a CSV (`time,<joint>,...`, radians) at 30 fps. Joints a clip leaves out hold their
default (0, or the nearest limit). One clip passes every check; each other clip is built to trip
exactly one check of `rehearse validate`, except lean_topples.csv, whose imbalance makes it fall
in the physics replay too. The expected verdicts are listed in README.md beside this file and
asserted by tests/apps/examples_test.cc.
"""
import math
import os

FPS = 30
HERE = os.path.dirname(os.path.abspath(__file__))


def smooth(t, t0, t1):
    """0 before t0, 1 after t1, a cosine ramp between (zero velocity at both ends)."""
    if t <= t0:
        return 0.0
    if t >= t1:
        return 1.0
    return 0.5 - 0.5 * math.cos(math.pi * (t - t0) / (t1 - t0))


def bump(t, t0, t1):
    """0 outside [t0, t1], rising to 1 at the middle and back, smoothly."""
    if t <= t0 or t >= t1:
        return 0.0
    return 0.5 - 0.5 * math.cos(2 * math.pi * (t - t0) / (t1 - t0))


def write(name, duration_s, pose, base=None):
    frames = int(round(duration_s * FPS)) + 1
    rows = [pose(i / FPS) for i in range(frames)]
    joints = sorted({j for row in rows for j in row})
    header = ["time"] + joints
    if base:
        header += ["base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz"]
    with open(os.path.join(HERE, name), "w") as out:
        out.write(",".join(header) + "\n")
        for i, row in enumerate(rows):
            t = i / FPS
            cells = ["%.6f" % t] + ["%.6f" % row.get(j, 0.0) for j in joints]
            if base:
                cells += ["%.6f" % v for v in base(t)]
            out.write(",".join(cells) + "\n")


STANDING_PELVIS_Z = 0.93


def wave(t):
    """Passes everything: the right arm rises to the side and waves, the head follows."""
    up = smooth(t, 0.0, 1.0) * (1 - smooth(t, 4.0, 5.0))
    waving = math.sin(2 * math.pi * 1.2 * (t - 1.0)) * bump(t, 1.0, 4.0)
    return {
        "right_shoulder_roll_joint": -1.3 * up,
        "right_shoulder_yaw_joint": 0.3 * up,
        "right_elbow_pitch_joint": -1.5 * up + 0.3 * waving * up,
        "head_yaw_joint": -0.3 * up,
        "R_index_proximal_joint": 0.1 * up,
    }


def squat(t):
    """Passes everything: a slow squat, torso upright, feet flat, arms forward for balance."""
    s = bump(t, 0.0, 5.0)
    return {
        "left_hip_pitch_joint": -0.7 * s, "right_hip_pitch_joint": -0.7 * s,
        "left_knee_pitch_joint": 1.4 * s, "right_knee_pitch_joint": 1.4 * s,
        "left_ankle_pitch_joint": -0.7 * s, "right_ankle_pitch_joint": -0.7 * s,
        "left_shoulder_pitch_joint": -0.8 * s, "right_shoulder_pitch_joint": -0.8 * s,
    }


def arm_through_torso(t):
    """self_collision: the left forearm swings inward at waist height, into the torso."""
    s = smooth(t, 0.0, 1.5) * (1 - smooth(t, 2.5, 4.0))
    return {
        "left_elbow_pitch_joint": -1.57 * smooth(t, 0.0, 0.75) * (1 - smooth(t, 3.25, 4.0)),
        "left_shoulder_yaw_joint": -1.57 * s,
    }


def lean_topples(t):
    """balance and physics_replay: the torso leans forward until the centre of mass passes the
    toes; the robot falls over in the replay, as the quasi-static check predicts."""
    s = bump(t, 0.5, 1.5)
    return {
        "waist_pitch_joint": 1.0 * s,
        "left_shoulder_pitch_joint": -1.5 * s, "right_shoulder_pitch_joint": -1.5 * s,
    }


def lift_foot(t):
    """balance: the left foot lifts off the floor while the base follows its own trajectory (a
    gait controller's job on the real robot, so the physics replay assists the base and
    passes), but the centre of mass stays between the feet, outside the right foot alone."""
    s = bump(t, 0.0, 3.0)
    return {
        "left_hip_pitch_joint": -0.4 * s,
        "left_knee_pitch_joint": 0.8 * s,
        "left_ankle_pitch_joint": -0.4 * s,
    }


def standing_base(t):
    return (0.0, 0.0, STANDING_PELVIS_Z, 1.0, 0.0, 0.0, 0.0)


def fast_swing(t):
    """joint_velocity: both arms swing ±1.5 rad at 1.1 Hz, peaking at 10.4 rad/s against the
    10 rad/s shoulder limit while staying far under the acceleration limit."""
    s = smooth(t, 0.0, 0.5) * (1 - smooth(t, 2.5, 3.0))
    w = 2 * math.pi * 1.1
    return {
        "left_shoulder_pitch_joint": 1.5 * s * math.sin(w * t),
        "right_shoulder_pitch_joint": -1.5 * s * math.sin(w * t),
    }


def elbow_jitter(t):
    """joint_acceleration: the left elbow shivers in a triangle wave (±0.1 rad, 4-frame period):
    slow enough for its speed limit, but the velocity reverses every other frame."""
    frame = int(round(t * FPS))
    phase = frame % 4
    tri = [0.0, 0.1, 0.0, -0.1][phase] if 15 <= frame <= 75 else 0.0
    return {"left_elbow_pitch_joint": -0.5 + tri}


def head_past_limit(t):
    """joint_position: the head turns slowly to 1.55 rad, past its 1.4 rad limit."""
    return {"head_yaw_joint": 1.55 * bump(t, 0.0, 4.0)}


def sunk_stance(t):
    """ground: a motion with its own base trajectory that sinks the feet 3 cm into the floor."""
    return {"left_shoulder_pitch_joint": -0.3 * bump(t, 0.0, 3.0)}


def sunk_base(t):
    return (0.0, 0.0, STANDING_PELVIS_Z - 0.03 * smooth(t, 0.0, 1.0), 1.0, 0.0, 0.0, 0.0)


def fast_bow(t):
    """physics_replay: a quick deep bow. Every joint stays inside its limits and the pose is
    quasi-statically balanced, but the waist needs more torque than its actuator has."""
    s = bump(t, 0.5, 1.1)
    return {"waist_pitch_joint": 0.7 * s, "head_pitch_joint": 0.3 * s}


if __name__ == "__main__":
    write("wave.csv", 5.0, wave)
    write("squat.csv", 5.0, squat)
    write("arm_through_torso.csv", 4.0, arm_through_torso)
    write("lean_topples.csv", 3.0, lean_topples)
    write("lift_foot.csv", 3.0, lift_foot, base=standing_base)
    write("fast_swing.csv", 3.0, fast_swing)
    write("elbow_jitter.csv", 3.0, elbow_jitter)
    write("head_past_limit.csv", 4.0, head_past_limit)
    write("sunk_stance.csv", 3.0, sunk_stance, base=sunk_base)
    write("fast_bow.csv", 2.5, fast_bow)
