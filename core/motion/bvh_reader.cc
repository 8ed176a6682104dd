#include "core/motion/bvh_reader.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace rehearse::core {
namespace {

enum class Channel { kXpos, kYpos, kZpos, kXrot, kYrot, kZrot };

struct BvhJoint {
  std::string name;
  int parent = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<Channel> channels;
  // Index of this joint's first value in a frame row.
  int first_value = 0;
};

// Whitespace-separated tokens with the line each came from.
class Tokens {
 public:
  Tokens(const std::string& path, std::istream& in) : path_(path) {
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      std::istringstream words(line);
      std::string word;
      while (words >> word) tokens_.push_back({word, number});
    }
  }
  bool done() const { return next_ >= tokens_.size(); }
  int line() const {
    if (tokens_.empty()) return 1;
    return next_ < tokens_.size() ? tokens_[next_].line : tokens_.back().line;
  }
  const std::string& Peek() const {
    static const std::string kEnd;
    return done() ? kEnd : tokens_[next_].text;
  }
  std::string Take(const std::string& what) {
    if (done()) Fail("expected " + what + ", found the end of the file");
    return tokens_[next_++].text;
  }
  void Expect(const std::string& word) {
    const int at = line();
    const std::string found = Take("'" + word + "'");
    if (found != word) FailAt(at, "expected '" + word + "', found '" + found + "'");
  }
  double Number(const std::string& what) {
    const int at = line();
    const std::string text = Take(what);
    double v = 0.0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, v);
    if (ec != std::errc() || ptr != end || !std::isfinite(v)) {
      FailAt(at, "expected " + what + " (a finite number), found '" + text + "'");
    }
    return v;
  }
  [[noreturn]] void Fail(const std::string& message) const { FailAt(line(), message); }
  [[noreturn]] void FailAt(int at, const std::string& message) const {
    throw std::runtime_error(path_ + ":" + std::to_string(at) + ": " + message);
  }

 private:
  struct Token {
    std::string text;
    int line;
  };
  std::string path_;
  std::vector<Token> tokens_;
  size_t next_ = 0;
};

Channel ParseChannel(Tokens& tokens) {
  const int at = tokens.line();
  const std::string name = tokens.Take("a channel name");
  if (name == "Xposition") return Channel::kXpos;
  if (name == "Yposition") return Channel::kYpos;
  if (name == "Zposition") return Channel::kZpos;
  if (name == "Xrotation") return Channel::kXrot;
  if (name == "Yrotation") return Channel::kYrot;
  if (name == "Zrotation") return Channel::kZrot;
  tokens.FailAt(at, "unknown channel '" + name + "' (expected X/Y/Z position or rotation)");
}

Eigen::Vector3d ParseOffset(Tokens& tokens) {
  tokens.Expect("OFFSET");
  Eigen::Vector3d offset;
  for (int i = 0; i < 3; ++i) offset[i] = tokens.Number("an OFFSET value");
  return offset;
}

// Parses one JOINT/ROOT body (after its name) and its children, depth first.
void ParseJoint(Tokens& tokens, const std::string& name, int parent, int* values,
                std::vector<BvhJoint>* joints) {
  tokens.Expect("{");
  BvhJoint joint;
  joint.name = name;
  joint.parent = parent;
  joint.offset = ParseOffset(tokens);
  if (tokens.Peek() == "CHANNELS") {
    tokens.Take("CHANNELS");
    const int at = tokens.line();
    const double count = tokens.Number("a channel count");
    if (count < 0 || count > 6 || count != std::floor(count)) {
      tokens.FailAt(at, "joint '" + name + "': expected 0 to 6 channels");
    }
    for (int i = 0; i < static_cast<int>(count); ++i)
      joint.channels.push_back(ParseChannel(tokens));
  }
  joint.first_value = *values;
  *values += static_cast<int>(joint.channels.size());
  const int index = static_cast<int>(joints->size());
  joints->push_back(joint);
  while (tokens.Peek() != "}") {
    const int at = tokens.line();
    const std::string keyword = tokens.Take("JOINT, End Site or '}'");
    if (keyword == "JOINT") {
      ParseJoint(tokens, tokens.Take("a joint name"), index, values, joints);
    } else if (keyword == "End") {
      tokens.Expect("Site");
      tokens.Expect("{");
      BvhJoint end;
      end.name = name + "_end";
      end.parent = index;
      end.offset = ParseOffset(tokens);
      end.first_value = *values;
      tokens.Expect("}");
      joints->push_back(end);
    } else {
      tokens.FailAt(
          at, "expected JOINT, End Site or '}' in joint '" + name + "', found '" + keyword + "'");
    }
  }
  tokens.Expect("}");
}

// World positions and rotations of all joints for one frame's values (file units, BVH axes).
void Evaluate(const std::vector<BvhJoint>& joints, const double* values,
              std::vector<Eigen::Vector3d>* p_world, std::vector<Eigen::Matrix3d>* R_world) {
  p_world->resize(joints.size());
  R_world->resize(joints.size());
  for (size_t j = 0; j < joints.size(); ++j) {
    const BvhJoint& joint = joints[j];
    Eigen::Vector3d translation = joint.offset;
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    for (size_t c = 0; c < joint.channels.size(); ++c) {
      const double v = values == nullptr ? 0.0 : values[joint.first_value + static_cast<int>(c)];
      const double a = v * M_PI / 180.0;
      switch (joint.channels[c]) {
        case Channel::kXpos:
          translation.x() += v;
          break;
        case Channel::kYpos:
          translation.y() += v;
          break;
        case Channel::kZpos:
          translation.z() += v;
          break;
        case Channel::kXrot:
          R = R * Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
          break;
        case Channel::kYrot:
          R = R * Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
          break;
        case Channel::kZrot:
          R = R * Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
          break;
      }
    }
    if (joint.parent < 0) {
      (*p_world)[j] = translation;
      (*R_world)[j] = R;
    } else {
      const auto parent = static_cast<size_t>(joint.parent);
      (*p_world)[j] = (*p_world)[parent] + (*R_world)[parent] * translation;
      (*R_world)[j] = (*R_world)[parent] * R;
    }
  }
}

}  // namespace

HumanMotion ReadBvh(const std::string& path, const BvhReadOptions& options, BvhReadReport* report) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  Tokens tokens(path, in);
  if (tokens.done()) throw std::runtime_error(path + ": empty file");
  tokens.Expect("HIERARCHY");
  tokens.Expect("ROOT");
  std::vector<BvhJoint> joints;
  int values_per_frame = 0;
  ParseJoint(tokens, tokens.Take("the root joint's name"), -1, &values_per_frame, &joints);
  if (tokens.done()) tokens.Fail("no MOTION block after the hierarchy");
  tokens.Expect("MOTION");
  tokens.Expect("Frames:");
  const int frames_line = tokens.line();
  const double declared = tokens.Number("the frame count");
  if (declared < 1 || declared != std::floor(declared)) {
    tokens.FailAt(frames_line, "expected a frame count >= 1");
  }
  tokens.Expect("Frame");
  tokens.Expect("Time:");
  const int time_line = tokens.line();
  const double frame_time = tokens.Number("the frame time");
  if (frame_time <= 0.0) tokens.FailAt(time_line, "expected a frame time > 0 s");

  // Frame rows: values_per_frame numbers each, on their own lines.
  const auto frames = static_cast<int>(declared);
  std::vector<double> values;
  values.reserve(static_cast<size_t>(frames) * static_cast<size_t>(values_per_frame));
  int rows = 0;
  while (!tokens.done()) {
    const int row_line = tokens.line();
    int count = 0;
    while (!tokens.done() && tokens.line() == row_line) {
      values.push_back(tokens.Number("a channel value"));
      ++count;
    }
    if (count != values_per_frame) {
      tokens.FailAt(row_line, "frame row has " + std::to_string(count) + " values, expected " +
                                  std::to_string(values_per_frame));
    }
    ++rows;
  }
  if (rows != frames) {
    throw std::runtime_error(path + ":" + std::to_string(frames_line) +
                             ": Frames: " + std::to_string(frames) + " but the file has " +
                             std::to_string(rows) + " frame rows");
  }

  // Units from the rest skeleton's height.
  std::vector<Eigen::Vector3d> p_world;
  std::vector<Eigen::Matrix3d> R_world;
  Evaluate(joints, nullptr, &p_world, &R_world);
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  for (const Eigen::Vector3d& p : p_world) {
    low = std::min(low, p.y());
    high = std::max(high, p.y());
  }
  BvhReadReport decided;
  decided.rest_height = high - low;
  if (options.scale > 0.0) {
    decided.scale = options.scale;
    decided.unit = "--bvh-scale";
  } else {
    const std::vector<std::pair<double, std::string>> units = {
        {1.0, "metres"},
        {0.01, "centimetres"},
        {0.0254, "inches"},
        {0.0254 / 0.45, "CMU units (1/0.45 inch)"}};
    for (const auto& [scale, name] : units) {
      const double height_m = decided.rest_height * scale;
      if (height_m >= 1.2 && height_m <= 2.3) {
        decided.scale = scale;
        decided.unit = name;
        break;
      }
    }
    if (decided.unit.empty()) {
      std::ostringstream message;
      message << path << ": cannot tell the unit from the rest skeleton's height ("
              << decided.rest_height
              << " file units is no human height in m, cm, inches or CMU units): pass --bvh-scale";
      throw std::runtime_error(message.str());
    }
  }

  HumanMotion motion;
  motion.source = path;
  motion.fps = 1.0 / frame_time;
  for (const BvhJoint& joint : joints) {
    motion.skeleton.names.push_back(joint.name);
    motion.skeleton.parents.push_back(joint.parent);
  }
  const Eigen::Matrix3d M = YUpToRobotFrame();
  const auto num_joints = static_cast<Eigen::Index>(joints.size());
  motion.positions_m.reserve(static_cast<size_t>(frames));
  motion.orientations.emplace();
  motion.orientations->reserve(static_cast<size_t>(frames));
  for (int f = 0; f < frames; ++f) {
    Evaluate(joints, values.data() + static_cast<size_t>(f) * static_cast<size_t>(values_per_frame),
             &p_world, &R_world);
    Eigen::Matrix3Xd positions(3, num_joints);
    std::vector<Eigen::Quaterniond> orientations(joints.size());
    for (size_t j = 0; j < joints.size(); ++j) {
      positions.col(static_cast<Eigen::Index>(j)) = decided.scale * (M * p_world[j]);
      orientations[j] = Eigen::Quaterniond(M * R_world[j]).normalized();
    }
    motion.positions_m.push_back(std::move(positions));
    motion.orientations->push_back(std::move(orientations));
  }
  if (report != nullptr) *report = decided;
  return motion;
}

}  // namespace rehearse::core
