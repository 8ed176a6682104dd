#pragma once

#include <string>

#include "core/face/blendshape_track.h"

namespace rehearse::core {

/// Errors between two face tracks, as the speech2head paper defines them: per frame the L2 norm
/// of the difference over a set of coefficients, averaged over frames.
struct FaceErrors {
  /// Lip sync error: the lip set, the ARKit jaw and mouth shapes jawForward … mouthUpperUpRight
  /// (27 coefficients; tongueOut is not among them).
  double lse = 0.0;
  /// Emotion sync error: every other coefficient (eyes, brows, cheeks, nose) and the three
  /// head angles (rad), without the blinks and tongueOut.
  double ese = 0.0;
  /// Blink error: eyeBlinkLeft and eyeBlinkRight, reported on their own.
  double blink = 0.0;
  /// The coefficient with the largest mean absolute error, and that error.
  std::string worst_input;
  double worst_mean_abs = 0.0;
  int frames = 0;
};

/// True for the coefficients ESE covers (face input index 0..54).
bool IsEmotionInput(int index);

/// Compares `other` against `reference` frame by frame. Throws std::invalid_argument when the
/// frame counts differ.
FaceErrors CompareFaceTracks(const BlendshapeTrack& reference, const BlendshapeTrack& other);

}  // namespace rehearse::core
