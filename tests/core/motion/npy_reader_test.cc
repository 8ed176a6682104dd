#include "core/motion/npy_reader.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rehearse::core {
namespace {

using ::testing::HasSubstr;

// Writes an .npy file byte by byte, so tests need no NumPy.
std::string WriteNpy(const std::string& name, int version, const std::string& descr,
                     const std::string& shape, const std::vector<double>& data,
                     const std::string& fortran = "False", size_t drop_bytes = 0) {
  const std::string path = ::testing::TempDir() + "/" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
                           name;
  std::string header =
      "{'descr': " + descr + ", 'fortran_order': " + fortran + ", 'shape': " + shape + ", }";
  const size_t prefix = version == 1 ? 10 : 12;
  while ((prefix + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string bytes = "\x93NUMPY";
  bytes += static_cast<char>(version);
  bytes += '\0';
  const size_t n = header.size();
  if (version == 1) {
    bytes += static_cast<char>(n & 0xff);
    bytes += static_cast<char>((n >> 8) & 0xff);
  } else {
    for (int i = 0; i < 4; ++i) bytes += static_cast<char>((n >> (8 * i)) & 0xff);
  }
  bytes += header;
  for (double v : data) {
    if (descr == "'<f8'") {
      char raw[8];
      std::memcpy(raw, &v, 8);
      bytes.append(raw, 8);
    } else {
      const auto f = static_cast<float>(v);
      char raw[4];
      std::memcpy(raw, &f, 4);
      bytes.append(raw, 4);
    }
  }
  bytes.resize(bytes.size() - drop_bytes);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// T frames of 22 joints: joint j at source (x, y, z) = (j, 10 f, -j) so positions identify
// their frame and joint.
std::vector<double> Frames(int frames) {
  std::vector<double> data;
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < 22; ++j) {
      data.push_back(j);
      data.push_back(10.0 * f);
      data.push_back(-j);
    }
  }
  return data;
}

std::string Error(const std::string& path, const NpyReadOptions& options = {}) {
  try {
    ReadHumanMl3dNpy(path, options);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a refusal of " << path;
  return {};
}

TEST(NpyReaderTest, SkeletonFollowsTheDatasetChains) {
  const HumanSkeleton skeleton = HumanMl3dSkeleton();
  ASSERT_EQ(skeleton.num_joints(), 22);
  EXPECT_EQ(skeleton.names[15], "head");
  EXPECT_EQ(skeleton.parents[15], 12);
  EXPECT_EQ(skeleton.parents[21], 19);
  EXPECT_EQ(skeleton.parents[13], 9);
  EXPECT_EQ(skeleton.parents[0], -1);
  for (int j = 1; j < 22; ++j) EXPECT_LT(skeleton.parents[static_cast<size_t>(j)], j);
}

TEST(NpyReaderTest, ReadsAllVersionsAndDtypesIntoTheRobotFrame) {
  for (int version : {1, 2, 3}) {
    for (const std::string descr : {"'<f4'", "'<f8'"}) {
      const std::string path =
          WriteNpy("v" + std::to_string(version) + ".npy", version, descr, "(3, 22, 3)", Frames(3));
      const HumanMotion motion = ReadHumanMl3dNpy(path);
      ASSERT_EQ(motion.num_frames(), 3);
      EXPECT_DOUBLE_EQ(motion.fps, 20.0);
      // Source (x, y, z) = (5, 20, -5) at frame 2, joint 5 → robot (z, x, y) = (-5, 5, 20).
      EXPECT_TRUE(motion.positions_m[2].col(5).isApprox(Eigen::Vector3d(-5, 5, 20)))
          << "version " << version << " " << descr;
    }
  }
}

TEST(NpyReaderTest, ReadsASampleOfAnMdmBatch) {
  // (B=2, 22, 3, T=4): time is the fastest index. Sample 1 has x = 100 + j + t.
  std::vector<double> data;
  for (int b = 0; b < 2; ++b) {
    for (int j = 0; j < 22; ++j) {
      for (int c = 0; c < 3; ++c) {
        for (int t = 0; t < 4; ++t) data.push_back(c == 0 ? 100.0 * b + j + t : c);
      }
    }
  }
  const std::string path = WriteNpy("batch.npy", 1, "'<f4'", "(2, 22, 3, 4)", data);
  NpyReadOptions options;
  options.sample = 1;
  options.fps = 30.0;
  const HumanMotion motion = ReadHumanMl3dNpy(path, options);
  ASSERT_EQ(motion.num_frames(), 4);
  EXPECT_DOUBLE_EQ(motion.fps, 30.0);
  EXPECT_DOUBLE_EQ(motion.positions_m[3].col(7).y(), 100.0 + 7 + 3);
  options.sample = 2;
  EXPECT_THAT(Error(path, options), HasSubstr("--sample 2 outside the batch of 2 samples"));
}

TEST(NpyReaderTest, RefusesMalformedFiles) {
  EXPECT_THAT(Error(WriteNpy("shape.npy", 1, "'<f4'", "(3, 21, 3)", std::vector<double>(189))),
              HasSubstr("shape (3, 21, 3) (expected (T, 22, 3)"));
  EXPECT_THAT(Error(WriteNpy("int.npy", 1, "'<i4'", "(1, 22, 3)", Frames(1))),
              HasSubstr("dtype '<i4'"));
  EXPECT_THAT(Error(WriteNpy("big.npy", 1, "'>f4'", "(1, 22, 3)", Frames(1))),
              HasSubstr("dtype '>f4'"));
  EXPECT_THAT(Error(WriteNpy("fortran.npy", 1, "'<f4'", "(1, 22, 3)", Frames(1), "True")),
              HasSubstr("Fortran-ordered"));
  EXPECT_THAT(Error(WriteNpy("pickle.npy", 1, "'|O'", "()", {})), HasSubstr("pickled object"));
  EXPECT_THAT(Error(WriteNpy("short.npy", 1, "'<f4'", "(4, 22, 3)", Frames(4), "False", 5)),
              HasSubstr("truncated data: shape (4, 22, 3) needs 1056 bytes, the file holds 1051"));
  std::vector<double> with_nan = Frames(2);
  with_nan[22 * 3 + 4 * 3 + 1] = std::nan("");
  EXPECT_THAT(Error(WriteNpy("nan.npy", 1, "'<f4'", "(2, 22, 3)", with_nan)),
              HasSubstr("frame 1, joint 4 (left_knee): expected finite numbers"));
  const std::string not_npy = ::testing::TempDir() + "/not_npy.npy";
  std::ofstream(not_npy) << "time,a\n0,1\n";
  EXPECT_THAT(Error(not_npy), HasSubstr("not a NumPy .npy file"));
  EXPECT_THAT(Error(::testing::TempDir() + "/missing.npy"), HasSubstr("cannot open"));
}

TEST(NpyReaderTest, ReadsTheRealHumanMl3dClip) {
  const std::string path = std::string(REHEARSE_SHARED_DATA_DIR) + "/motions/humanml3d/012314.npy";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "third-party data absent: " << path;
  const HumanMotion motion = ReadHumanMl3dNpy(path);
  ASSERT_EQ(motion.num_frames(), 170);
  EXPECT_NEAR(motion.duration_s(), 169 / 20.0, 1e-12);
  const Eigen::Matrix3Xd& p = motion.positions_m[0];
  const HumanSkeleton& s = motion.skeleton;
  // z is up: the head is above the pelvis, the pelvis above the ankles, the feet near z = 0.
  EXPECT_GT(p(2, s.Find("head")), p(2, s.Find("pelvis")) + 0.3);
  EXPECT_GT(p(2, s.Find("pelvis")), p(2, s.Find("left_ankle")) + 0.6);
  EXPECT_LT(std::abs(p(2, s.Find("left_foot"))), 0.1);
  // y is left, x is forward: the left hip is on +y, the toes ahead of the ankles.
  EXPECT_GT(p(1, s.Find("left_hip")), p(1, s.Find("right_hip")));
  EXPECT_GT(p(0, s.Find("left_foot")), p(0, s.Find("left_ankle")));
}

}  // namespace
}  // namespace rehearse::core
