#include "core/motion/npy_reader.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace rehearse::core {
namespace {

constexpr int kJoints = 22;

[[noreturn]] void Fail(const std::string& path, const std::string& message) {
  throw std::runtime_error(path + ": " + message);
}

// The value of `key` in the header dict, e.g. "'<f4'" for 'descr'.
std::string HeaderValue(const std::string& header, const std::string& key,
                        const std::string& path) {
  const std::string quoted = "'" + key + "'";
  const size_t at = header.find(quoted);
  if (at == std::string::npos) Fail(path, "npy header has no '" + key + "': " + header);
  size_t start = header.find(':', at + quoted.size());
  if (start == std::string::npos) Fail(path, "malformed npy header: " + header);
  ++start;
  while (start < header.size() && header[start] == ' ') ++start;
  size_t end = start;
  if (header[start] == '(') {
    end = header.find(')', start);
    if (end == std::string::npos) Fail(path, "malformed npy shape: " + header);
    ++end;
  } else {
    while (end < header.size() && header[end] != ',' && header[end] != '}') ++end;
  }
  std::string value = header.substr(start, end - start);
  while (!value.empty() && value.back() == ' ') value.pop_back();
  return value;
}

std::vector<long long> ParseShape(const std::string& text, const std::string& path) {
  std::vector<long long> shape;
  std::string inner = text.substr(1, text.size() - 2);
  std::stringstream in(inner);
  std::string item;
  while (std::getline(in, item, ',')) {
    size_t a = item.find_first_not_of(' ');
    if (a == std::string::npos) continue;
    const std::string number = item.substr(a, item.find_last_not_of(' ') - a + 1);
    try {
      size_t used = 0;
      shape.push_back(std::stoll(number, &used));
      if (used != number.size()) throw std::invalid_argument(number);
    } catch (const std::exception&) {
      Fail(path, "malformed npy shape " + text);
    }
  }
  return shape;
}

std::string ShapeText(const std::vector<long long>& shape) {
  std::string text = "(";
  for (size_t i = 0; i < shape.size(); ++i) text += (i ? ", " : "") + std::to_string(shape[i]);
  return text + (shape.size() == 1 ? ",)" : ")");
}

}  // namespace

HumanSkeleton HumanMl3dSkeleton() {
  HumanSkeleton skeleton;
  skeleton.names = {"pelvis",     "left_hip",      "right_hip",      "spine1",      "left_knee",
                    "right_knee", "spine2",        "left_ankle",     "right_ankle", "spine3",
                    "left_foot",  "right_foot",    "neck",           "left_collar", "right_collar",
                    "head",       "left_shoulder", "right_shoulder", "left_elbow",  "right_elbow",
                    "left_wrist", "right_wrist"};
  skeleton.parents.assign(kJoints, -1);
  // The dataset's kinematic chains; each joint's parent is the one before it in its chain.
  const std::vector<std::vector<int>> chains = {{0, 2, 5, 8, 11},
                                                {0, 1, 4, 7, 10},
                                                {0, 3, 6, 9, 12, 15},
                                                {9, 14, 17, 19, 21},
                                                {9, 13, 16, 18, 20}};
  for (const auto& chain : chains) {
    for (size_t i = 1; i < chain.size(); ++i) {
      skeleton.parents[static_cast<size_t>(chain[i])] = chain[i - 1];
    }
  }
  return skeleton;
}

HumanMotion ReadHumanMl3dNpy(const std::string& path, const NpyReadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot open");
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const char kMagic[] = "\x93NUMPY";
  if (bytes.size() < 10 || std::memcmp(bytes.data(), kMagic, 6) != 0) {
    Fail(path, "not a NumPy .npy file (no \\x93NUMPY magic)");
  }
  const int major = static_cast<unsigned char>(bytes[6]);
  size_t header_length = 0;
  size_t header_start = 0;
  if (major == 1) {
    header_length = static_cast<unsigned char>(bytes[8]) |
                    (static_cast<size_t>(static_cast<unsigned char>(bytes[9])) << 8);
    header_start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) Fail(path, "truncated npy header");
    for (int i = 0; i < 4; ++i) {
      header_length |=
          static_cast<size_t>(static_cast<unsigned char>(bytes[8 + static_cast<size_t>(i)]))
          << (8 * i);
    }
    header_start = 12;
  } else {
    Fail(path, "npy format version " + std::to_string(major) + " (expected 1, 2 or 3)");
  }
  if (bytes.size() < header_start + header_length) Fail(path, "truncated npy header");
  const std::string header(bytes.data() + header_start, header_length);
  const std::string descr = HeaderValue(header, "descr", path);
  const std::string fortran = HeaderValue(header, "fortran_order", path);
  const std::vector<long long> shape = ParseShape(HeaderValue(header, "shape", path), path);

  if (descr.find('O') != std::string::npos) {
    Fail(path, "a pickled object array (dtype " + descr +
                   "), such as MDM's results.npy dict: save its 'motion' array with np.save and "
                   "read that");
  }
  size_t item = 0;
  if (descr == "'<f4'") {
    item = 4;
  } else if (descr == "'<f8'") {
    item = 8;
  } else {
    Fail(path, "dtype " + descr + " (expected little-endian float32 '<f4' or float64 '<f8')");
  }
  if (fortran != "False") Fail(path, "Fortran-ordered array (expected C order)");

  // (T, 22, 3): frame-major. (B, 22, 3, T): time is the fastest index.
  const bool single = shape.size() == 3 && shape[1] == kJoints && shape[2] == 3;
  const bool batch = shape.size() == 4 && shape[1] == kJoints && shape[2] == 3;
  if (!single && !batch) {
    Fail(path, "shape " + ShapeText(shape) + " (expected (T, 22, 3) or a (B, 22, 3, T) batch)");
  }
  long long count = 1;
  for (long long d : shape) {
    if (d < 0) Fail(path, "negative dimension in shape " + ShapeText(shape));
    count *= d;
  }
  const long long frames = single ? shape[0] : shape[3];
  if (frames < 1) Fail(path, "shape " + ShapeText(shape) + " holds no frames");
  if (batch && (options.sample < 0 || options.sample >= shape[0])) {
    Fail(path, "--sample " + std::to_string(options.sample) + " outside the batch of " +
                   std::to_string(shape[0]) + " samples");
  }
  const size_t data_start = header_start + header_length;
  const size_t expected = static_cast<size_t>(count) * item;
  if (bytes.size() - data_start < expected) {
    Fail(path, "truncated data: shape " + ShapeText(shape) + " needs " + std::to_string(expected) +
                   " bytes, the file holds " + std::to_string(bytes.size() - data_start));
  }
  if (!(options.fps > 0.0)) Fail(path, "frame rate must be > 0");

  auto value = [&](long long index) {
    const char* p = bytes.data() + data_start + static_cast<size_t>(index) * item;
    if (item == 4) {
      float f = 0;
      std::memcpy(&f, p, 4);
      return static_cast<double>(f);
    }
    double d = 0;
    std::memcpy(&d, p, 8);
    return d;
  };

  HumanMotion motion;
  motion.skeleton = HumanMl3dSkeleton();
  motion.fps = options.fps;
  motion.source = path;
  motion.positions_m.assign(static_cast<size_t>(frames), Eigen::Matrix3Xd(3, kJoints));
  const Eigen::Matrix3d R = YUpToRobotFrame();
  for (long long f = 0; f < frames; ++f) {
    for (int j = 0; j < kJoints; ++j) {
      Eigen::Vector3d p;
      for (int c = 0; c < 3; ++c) {
        const long long index = single ? (f * kJoints + j) * 3 + c
                                       : ((options.sample * kJoints + j) * 3 + c) * frames + f;
        p[c] = value(index);
      }
      if (!p.allFinite()) {
        Fail(path, "frame " + std::to_string(f) + ", joint " + std::to_string(j) + " (" +
                       motion.skeleton.names[static_cast<size_t>(j)] +
                       "): expected finite numbers");
      }
      motion.positions_m[static_cast<size_t>(f)].col(j) = R * p;
    }
  }
  return motion;
}

}  // namespace rehearse::core
