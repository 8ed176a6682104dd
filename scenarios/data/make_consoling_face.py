#!/usr/bin/env python3
"""Writes consoling_face.csv, the face track of scenarios/consoling.yaml (standard library only).

    python3 scenarios/data/make_consoling_face.py

Live Link Face CSV: `Timecode,BlendShapeCount,` then the 52 ARKit blendshapes in Apple's order
(EyeBlinkLeft first), then HeadYaw, HeadPitch, HeadRoll and the eye rotations (61 values, as
BlendShapeCount says). Timecode `HH:MM:SS:FF.mmm` at 30 frames/s. The expression: a caring,
sad-sympathetic face (inner brows up, mouth corners a little down, soft squint), blinks every
2-3 s, the jaw moving while the robot speaks, the head tilted and slightly lowered.
"""
import math
import os

FPS = 30
SECONDS = 8.0
ARKIT = [
    "EyeBlinkLeft", "EyeLookDownLeft", "EyeLookInLeft", "EyeLookOutLeft", "EyeLookUpLeft",
    "EyeSquintLeft", "EyeWideLeft", "EyeBlinkRight", "EyeLookDownRight", "EyeLookInRight",
    "EyeLookOutRight", "EyeLookUpRight", "EyeSquintRight", "EyeWideRight", "JawForward",
    "JawRight", "JawLeft", "JawOpen", "MouthClose", "MouthFunnel", "MouthPucker", "MouthRight",
    "MouthLeft", "MouthSmileLeft", "MouthSmileRight", "MouthFrownLeft", "MouthFrownRight",
    "MouthDimpleLeft", "MouthDimpleRight", "MouthStretchLeft", "MouthStretchRight",
    "MouthRollLower", "MouthRollUpper", "MouthShrugLower", "MouthShrugUpper", "MouthPressLeft",
    "MouthPressRight", "MouthLowerDownLeft", "MouthLowerDownRight", "MouthUpperUpLeft",
    "MouthUpperUpRight", "BrowDownLeft", "BrowDownRight", "BrowInnerUp", "BrowOuterUpLeft",
    "BrowOuterUpRight", "CheekPuff", "CheekSquintLeft", "CheekSquintRight", "NoseSneerLeft",
    "NoseSneerRight", "TongueOut",
]
EXTRA = ["HeadYaw", "HeadPitch", "HeadRoll", "LeftEyeYaw", "LeftEyePitch", "LeftEyeRoll",
         "RightEyeYaw", "RightEyePitch", "RightEyeRoll"]
BLINKS_S = [0.9, 3.2, 5.6, 7.4]


def ramp(t, t0, t1):
    if t <= t0:
        return 0.0
    if t >= t1:
        return 1.0
    return 0.5 - 0.5 * math.cos(math.pi * (t - t0) / (t1 - t0))


def frame(t):
    mood = ramp(t, 0.0, 1.0) * (1.0 - ramp(t, SECONDS - 1.0, SECONDS))
    blink = max([max(0.0, 1.0 - abs(t - b) / 0.08) for b in BLINKS_S] + [0.0])
    talking = ramp(t, 0.8, 1.2) * (1.0 - ramp(t, 6.8, 7.2))
    jaw = talking * (0.18 + 0.14 * math.sin(2 * math.pi * 3.1 * t) * math.sin(2 * math.pi * 0.7 * t))
    v = {name: 0.0 for name in ARKIT + EXTRA}
    v["EyeBlinkLeft"] = v["EyeBlinkRight"] = blink
    v["EyeLookDownLeft"] = v["EyeLookDownRight"] = 0.15 * mood
    v["EyeSquintLeft"] = v["EyeSquintRight"] = 0.2 * mood
    v["JawOpen"] = max(0.0, jaw)
    v["MouthFrownLeft"] = v["MouthFrownRight"] = 0.3 * mood
    v["MouthSmileLeft"] = v["MouthSmileRight"] = 0.1 * mood * ramp(t, 5.0, 6.0)
    v["MouthPressLeft"] = v["MouthPressRight"] = 0.15 * mood * (1.0 - talking)
    v["BrowInnerUp"] = 0.6 * mood
    v["BrowDownLeft"] = v["BrowDownRight"] = 0.1 * mood
    v["CheekSquintLeft"] = v["CheekSquintRight"] = 0.1 * mood
    v["HeadPitch"] = 0.12 * mood
    v["HeadRoll"] = 0.1 * mood
    v["HeadYaw"] = 0.03 * math.sin(2 * math.pi * 0.25 * t) * mood
    return v


def timecode(f):
    total_s, ff = divmod(f, FPS)
    m, s = divmod(total_s, 60)
    return "10:%02d:%02d:%02d.000" % (m, s, ff)


def main():
    names = ARKIT + EXTRA
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "consoling_face.csv")
    with open(path, "w") as out:
        out.write(",".join(["Timecode", "BlendShapeCount"] + names) + "\n")
        for f in range(int(SECONDS * FPS) + 1):
            v = frame(f / FPS)
            out.write(",".join([timecode(f), str(len(names))] +
                               ["%.4f" % v[n] for n in names]) + "\n")


if __name__ == "__main__":
    main()
