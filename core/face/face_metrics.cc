#include "core/face/face_metrics.h"

#include <cmath>
#include <stdexcept>

namespace rehearse::core {

bool IsEmotionInput(int index) {
  if (index < 0 || index >= kNumFaceInputs) return false;
  return !IsLipCoefficient(index) && index != kBlinkLeftIndex && index != kBlinkRightIndex &&
         index != kTongueOutIndex;
}

FaceErrors CompareFaceTracks(const BlendshapeTrack& reference, const BlendshapeTrack& other) {
  if (reference.num_frames() != other.num_frames()) {
    throw std::invalid_argument(
        "face tracks differ in length: " + std::to_string(reference.num_frames()) + " and " +
        std::to_string(other.num_frames()) + " frames");
  }
  FaceErrors errors;
  errors.frames = reference.num_frames();
  if (errors.frames == 0) return errors;
  const Eigen::MatrixXd difference = other.values - reference.values;
  for (int f = 0; f < errors.frames; ++f) {
    double lip = 0.0, emotion = 0.0, blink = 0.0;
    for (int i = 0; i < kNumFaceInputs; ++i) {
      const double d2 = difference(f, i) * difference(f, i);
      if (IsLipCoefficient(i)) lip += d2;
      if (IsEmotionInput(i)) emotion += d2;
      if (i == kBlinkLeftIndex || i == kBlinkRightIndex) blink += d2;
    }
    errors.lse += std::sqrt(lip);
    errors.ese += std::sqrt(emotion);
    errors.blink += std::sqrt(blink);
  }
  errors.lse /= errors.frames;
  errors.ese /= errors.frames;
  errors.blink /= errors.frames;
  const Eigen::VectorXd mean_abs = difference.cwiseAbs().colwise().mean().transpose();
  Eigen::Index worst = 0;
  errors.worst_mean_abs = mean_abs.maxCoeff(&worst);
  errors.worst_input = std::string(FaceInputName(static_cast<int>(worst)));
  return errors;
}

}  // namespace rehearse::core
