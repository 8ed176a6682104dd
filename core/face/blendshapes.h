#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace rehearse::core {

/// Number of ARKit blendshape coefficients.
inline constexpr int kNumBlendshapes = 52;
/// Number of head angles that follow them in a face input vector (yaw, pitch, roll, rad).
inline constexpr int kNumHeadAngles = 3;
/// Length of a face input vector x: 52 blendshapes (0..1) then head yaw, pitch, roll (rad).
inline constexpr int kNumFaceInputs = kNumBlendshapes + kNumHeadAngles;

/// The 52 ARKit blendshape names in Apple's order (ARFaceAnchor, as Live Link Face writes
/// them): eyeBlinkLeft first, tongueOut last. Index i of a blendshape vector is kArkitNames[i].
inline constexpr std::array<std::string_view, kNumBlendshapes> kArkitNames = {"eyeBlinkLeft",
                                                                              "eyeLookDownLeft",
                                                                              "eyeLookInLeft",
                                                                              "eyeLookOutLeft",
                                                                              "eyeLookUpLeft",
                                                                              "eyeSquintLeft",
                                                                              "eyeWideLeft",
                                                                              "eyeBlinkRight",
                                                                              "eyeLookDownRight",
                                                                              "eyeLookInRight",
                                                                              "eyeLookOutRight",
                                                                              "eyeLookUpRight",
                                                                              "eyeSquintRight",
                                                                              "eyeWideRight",
                                                                              "jawForward",
                                                                              "jawRight",
                                                                              "jawLeft",
                                                                              "jawOpen",
                                                                              "mouthClose",
                                                                              "mouthFunnel",
                                                                              "mouthPucker",
                                                                              "mouthRight",
                                                                              "mouthLeft",
                                                                              "mouthSmileLeft",
                                                                              "mouthSmileRight",
                                                                              "mouthFrownLeft",
                                                                              "mouthFrownRight",
                                                                              "mouthDimpleLeft",
                                                                              "mouthDimpleRight",
                                                                              "mouthStretchLeft",
                                                                              "mouthStretchRight",
                                                                              "mouthRollLower",
                                                                              "mouthRollUpper",
                                                                              "mouthShrugLower",
                                                                              "mouthShrugUpper",
                                                                              "mouthPressLeft",
                                                                              "mouthPressRight",
                                                                              "mouthLowerDownLeft",
                                                                              "mouthLowerDownRight",
                                                                              "mouthUpperUpLeft",
                                                                              "mouthUpperUpRight",
                                                                              "browDownLeft",
                                                                              "browDownRight",
                                                                              "browInnerUp",
                                                                              "browOuterUpLeft",
                                                                              "browOuterUpRight",
                                                                              "cheekPuff",
                                                                              "cheekSquintLeft",
                                                                              "cheekSquintRight",
                                                                              "noseSneerLeft",
                                                                              "noseSneerRight",
                                                                              "tongueOut"};

/// Names of the head angles at indices 52..54 of a face input vector (rad; yaw + turns the
/// head to its left, pitch + nods the chin down, roll + tilts toward the right shoulder).
inline constexpr std::array<std::string_view, kNumHeadAngles> kHeadAngleNames = {
    "headYaw", "headPitch", "headRoll"};

/// Index of the first and last lip coefficient in Apple's order: the ARKit jaw and mouth shapes
/// jawForward (14) … mouthUpperUpRight (40). tongueOut is not among them.
inline constexpr int kFirstLipIndex = 14;
inline constexpr int kLastLipIndex = 40;
/// Indices of eyeBlinkLeft and eyeBlinkRight.
inline constexpr int kBlinkLeftIndex = 0;
inline constexpr int kBlinkRightIndex = 7;
/// Index of tongueOut.
inline constexpr int kTongueOutIndex = 51;

/// True for the lip set (LSE): jawForward … mouthUpperUpRight.
constexpr bool IsLipCoefficient(int index) {
  return index >= kFirstLipIndex && index <= kLastLipIndex;
}

/// The orders in which producers write the same coefficients.
enum class BlendshapeOrder {
  /// Apple's ARKit order (kArkitNames), as Live Link Face writes it.
  kApple,
  /// EmoTalk: the 52 names sorted alphabetically.
  kEmoTalk,
  /// MediaPipe FaceLandmarker: `_neutral` first, then 51 names alphabetically (no tongueOut).
  kMediaPipe,
};

/// "apple", "emotalk" or "mediapipe".
std::string_view BlendshapeOrderName(BlendshapeOrder order);

/// Parses an order name (case-insensitive); throws std::invalid_argument naming the choices.
BlendshapeOrder ParseBlendshapeOrder(std::string_view name);

/// The names of an order, position by position (MediaPipe's first is "_neutral").
const std::vector<std::string>& BlendshapeOrderNames(BlendshapeOrder order);

/// For each position of `order`, the index into kArkitNames, or -1 for MediaPipe's `_neutral`.
const std::vector<int>& BlendshapeOrderIndices(BlendshapeOrder order);

/// Index in kArkitNames of a name, matched case-insensitively ("EyeBlinkLeft" and
/// "eyeblinkleft" both give 0); -1 when it is not an ARKit blendshape.
int FindBlendshape(std::string_view name);

/// Index 0..2 of a head angle name (headYaw, headPitch, headRoll), case-insensitive; else -1.
int FindHeadAngle(std::string_view name);

/// Index 0..54 of a face input name (a blendshape or a head angle); else -1.
int FindFaceInput(std::string_view name);

/// Name of face input index 0..54.
std::string_view FaceInputName(int index);

/// "EyeBlinkLeft" for "eyeBlinkLeft": the PascalCase names Live Link Face writes.
std::string PascalCase(std::string_view name);

}  // namespace rehearse::core
