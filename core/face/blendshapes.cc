#include "core/face/blendshapes.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace rehearse::core {
namespace {

bool EqualsIgnoringCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

std::vector<std::string> AppleNames() { return {kArkitNames.begin(), kArkitNames.end()}; }

std::vector<std::string> SortedNames() {
  std::vector<std::string> names = AppleNames();
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> MediaPipeNames() {
  std::vector<std::string> names = SortedNames();
  names.erase(std::find(names.begin(), names.end(), "tongueOut"));
  names.insert(names.begin(), "_neutral");
  return names;
}

std::vector<int> IndicesOf(const std::vector<std::string>& names) {
  std::vector<int> indices;
  for (const std::string& name : names) indices.push_back(FindBlendshape(name));
  return indices;
}

}  // namespace

std::string_view BlendshapeOrderName(BlendshapeOrder order) {
  switch (order) {
    case BlendshapeOrder::kApple:
      return "apple";
    case BlendshapeOrder::kEmoTalk:
      return "emotalk";
    case BlendshapeOrder::kMediaPipe:
      return "mediapipe";
  }
  return "apple";
}

BlendshapeOrder ParseBlendshapeOrder(std::string_view name) {
  for (BlendshapeOrder order :
       {BlendshapeOrder::kApple, BlendshapeOrder::kEmoTalk, BlendshapeOrder::kMediaPipe}) {
    if (EqualsIgnoringCase(name, BlendshapeOrderName(order))) return order;
  }
  throw std::invalid_argument("unknown blendshape order '" + std::string(name) +
                              "' (expected apple, emotalk or mediapipe)");
}

const std::vector<std::string>& BlendshapeOrderNames(BlendshapeOrder order) {
  static const std::vector<std::string> apple = AppleNames();
  static const std::vector<std::string> emotalk = SortedNames();
  static const std::vector<std::string> mediapipe = MediaPipeNames();
  switch (order) {
    case BlendshapeOrder::kEmoTalk:
      return emotalk;
    case BlendshapeOrder::kMediaPipe:
      return mediapipe;
    case BlendshapeOrder::kApple:
      break;
  }
  return apple;
}

const std::vector<int>& BlendshapeOrderIndices(BlendshapeOrder order) {
  static const std::vector<int> apple = IndicesOf(BlendshapeOrderNames(BlendshapeOrder::kApple));
  static const std::vector<int> emotalk =
      IndicesOf(BlendshapeOrderNames(BlendshapeOrder::kEmoTalk));
  static const std::vector<int> mediapipe =
      IndicesOf(BlendshapeOrderNames(BlendshapeOrder::kMediaPipe));
  switch (order) {
    case BlendshapeOrder::kEmoTalk:
      return emotalk;
    case BlendshapeOrder::kMediaPipe:
      return mediapipe;
    case BlendshapeOrder::kApple:
      break;
  }
  return apple;
}

int FindBlendshape(std::string_view name) {
  for (int i = 0; i < kNumBlendshapes; ++i) {
    if (EqualsIgnoringCase(name, kArkitNames[static_cast<size_t>(i)])) return i;
  }
  return -1;
}

int FindHeadAngle(std::string_view name) {
  for (int i = 0; i < kNumHeadAngles; ++i) {
    if (EqualsIgnoringCase(name, kHeadAngleNames[static_cast<size_t>(i)])) return i;
  }
  return -1;
}

int FindFaceInput(std::string_view name) {
  const int blendshape = FindBlendshape(name);
  if (blendshape >= 0) return blendshape;
  const int angle = FindHeadAngle(name);
  return angle >= 0 ? kNumBlendshapes + angle : -1;
}

std::string_view FaceInputName(int index) {
  if (index < kNumBlendshapes) return kArkitNames[static_cast<size_t>(index)];
  return kHeadAngleNames[static_cast<size_t>(index - kNumBlendshapes)];
}

std::string PascalCase(std::string_view name) {
  std::string out(name);
  if (!out.empty()) out[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(out[0])));
  return out;
}

}  // namespace rehearse::core
