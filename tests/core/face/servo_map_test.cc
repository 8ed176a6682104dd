#include "core/face/servo_map.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/face/blendshape_track.h"
#include "core/face/face_metrics.h"
#include "core/face/face_solver.h"
#include "tests/core/face/face_fixture.h"

namespace rehearse::core {
namespace {

// Without rate limits or smoothing a single frame is the static map.
Eigen::VectorXd SolveStatic(const ServoMap& map, const Eigen::VectorXd& x, double symmetry = 1.0) {
  FaceSolverOptions options;
  options.smoothness = 0.0;
  options.symmetry = symmetry;
  FaceSolver solver(map, options);
  return solver.Solve(x, 0.0);
}

TEST(ServoMapTest, WeightsAreNonNegativeAndFitTheTemplates) {
  const ServoMap& map = BundledHead().map;
  ASSERT_EQ(map.weights.rows(), 25);
  ASSERT_EQ(map.weights.cols(), kNumFaceInputs);
  EXPECT_GE(map.weights.minCoeff(), 0.0);
  EXPECT_LT(map.fit.max_abs, 1e-4);
  // Blendshapes no template or calibration pair shows get no weight at all.
  EXPECT_LT(map.weights.col(kTongueOutIndex).norm(), 1e-12);
  EXPECT_LT(map.weights.col(FindBlendshape("cheekPuff")).norm(), 1e-12);
}

TEST(ServoMapTest, TheFaceAtRestPutsEveryServoAtNeutral) {
  const Head& head = BundledHead();
  const Eigen::VectorXd s = SolveStatic(head.map, Eigen::VectorXd::Zero(kNumFaceInputs));
  for (int j = 0; j < head.spec.size(); ++j) {
    EXPECT_EQ(s(j), head.spec.servos[static_cast<size_t>(j)].neutral) << head.map.joints[j];
  }
}

TEST(ServoMapTest, EachTemplateDrivesExactlyItsServo) {
  const Head& head = BundledHead();
  const ServoMap& map = head.map;
  for (const MotionTemplate& t : head.templates.templates) {
    const Eigen::VectorXd s = SolveStatic(map, t.pose.x);
    const Servo& servo = head.spec.servos[static_cast<size_t>(t.servo)];
    const double tolerance = 1e-6 * (servo.upper - servo.lower);
    for (int j = 0; j < map.num_servos(); ++j) {
      const Servo& other = head.spec.servos[static_cast<size_t>(j)];
      const double expected =
          j == t.servo ? (t.at_upper ? servo.upper : servo.lower) : other.neutral;
      EXPECT_NEAR(s(j), expected, tolerance)
          << "template of " << t.joint << " (" << t.pose.action << ") moves " << other.joint;
    }
    if (t.opposite) {
      const Eigen::VectorXd o = SolveStatic(map, t.opposite->x);
      EXPECT_NEAR(o(t.servo), t.at_upper ? servo.lower : servo.upper, tolerance) << t.joint;
    }
  }
}

TEST(ServoMapTest, FacesTheMechanismCanShowRoundTrip) {
  const Head& head = BundledHead();
  const ServoMap& map = head.map;
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    // A random servo pose inside the ranges, then the face it shows. Servos whose other ends
    // show the same blendshape (both inner brows: browInnerUp; both lip corners: mouthPucker)
    // can only show it together: ARKit has no one-sided browInnerUp.
    Eigen::VectorXd u(map.num_servos());
    for (int j = 0; j < map.num_servos(); ++j) {
      u(j) = map.u_lower(j) + unit(random) * (map.u_upper(j) - map.u_lower(j));
    }
    for (int j = 0; j < map.num_servos(); ++j) {
      for (int k = j + 1; k < map.num_servos(); ++k) {
        const bool share =
            ((map.other_poses.col(j).array() != 0.0) && (map.other_poses.col(k).array() != 0.0))
                .any();
        if (share && (u(j) < 0.0 || u(k) < 0.0)) {
          u(j) = u(k) = std::max({std::min(u(j), u(k)), map.u_lower(j), map.u_lower(k)});
        }
      }
    }
    const Eigen::VectorXd face = map.Reconstruct(map.ToPositions(u));
    // Exact without the symmetry term; with it, a face whose sides nearly agree is evened out
    // by at most half the symmetry tolerance (0.1 of a template).
    const Eigen::VectorXd exact = map.Reconstruct(SolveStatic(map, face, 0.0));
    EXPECT_LT((exact - face).cwiseAbs().maxCoeff(), 1e-6) << "trial " << trial;
    const Eigen::VectorXd s = SolveStatic(map, face);
    for (int j = 0; j < map.num_servos(); ++j) {
      EXPECT_GE(s(j), map.lower(j));
      EXPECT_LE(s(j), map.upper(j));
    }
    EXPECT_LT((map.Reconstruct(s) - face).cwiseAbs().maxCoeff(), 0.05) << "trial " << trial;
  }
}

TEST(ServoMapTest, FacesBeyondTheMechanismStayInBoundsAndReportSaturation) {
  const ServoMap& map = BundledHead().map;
  BlendshapeTrack track;
  track.times_s = {0.0, 0.5, 1.0};
  track.values = Eigen::MatrixXd::Zero(3, kNumFaceInputs);
  track.values(1, kNumBlendshapes) = 1.2;                // head yaw beyond 0.6 rad
  track.values(1, FindBlendshape("jawOpen")) = 1.0;      // fine on its own ...
  track.values(1, FindBlendshape("mouthFunnel")) = 1.0;  // ... but funnel opens it more
  track.values.row(2).head(kNumBlendshapes).setOnes();   // every blendshape at once
  FaceSolverOptions options;
  const FaceMapResult result = MapFaceTrack(map, track, options);
  for (int f = 0; f < 3; ++f) {
    for (int j = 0; j < map.num_servos(); ++j) {
      EXPECT_GE(result.servos.positions(f, j), map.lower(j));
      EXPECT_LE(result.servos.positions(f, j), map.upper(j));
    }
  }
  const auto find = [&](const std::string& joint, int frame) -> const SaturationEvent* {
    for (const SaturationEvent& e : result.events) {
      if (e.joint == joint && e.first_frame <= frame && frame <= e.last_frame) return &e;
    }
    return nullptr;
  };
  const SaturationEvent* yaw = find("neck_yaw_joint", 1);
  ASSERT_NE(yaw, nullptr);
  EXPECT_EQ(yaw->bound, ServoBound::kRange);
  EXPECT_NEAR(yaw->requested, 1.2, 1e-6);
  EXPECT_NEAR(yaw->reached, 0.6, 1e-12);
  EXPECT_NEAR(yaw->shortfall, 0.6, 1e-6);
  const SaturationEvent* jaw = find("jaw_joint", 1);
  ASSERT_NE(jaw, nullptr);
  EXPECT_GT(jaw->requested, 0.35);
  EXPECT_EQ(find("neck_yaw_joint", 0), nullptr);
  EXPECT_EQ(result.usage[0].saturated_frames, 1);
  // The jaw-alone face would have been reachable: no event for a plain jaw opening.
  BlendshapeTrack open = track;
  open.values.setZero();
  open.values(1, FindBlendshape("jawOpen")) = 1.0;
  EXPECT_TRUE(MapFaceTrack(map, open, {}).events.empty());
}

TEST(ServoMapTest, SymmetryHoldsWhereTheFaceIsSymmetricOnly) {
  const ServoMap& map = BundledHead().map;
  const int left = 17, right = 18;  // lip corners, vertical
  ASSERT_EQ(map.joints[left], "left_lip_corner_vertical_joint");
  FaceSolverOptions options;
  options.smoothness = 0.0;
  options.symmetry = 10.0;
  FaceSolver solver(map, options);
  // Nearly symmetric smile: pulled together.
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kNumFaceInputs);
  x(FindBlendshape("mouthSmileLeft")) = 0.52;
  x(FindBlendshape("mouthSmileRight")) = 0.48;
  solver.Solve(x, 0.0);
  EXPECT_NEAR(solver.normalised()(left), 0.5, 0.005);
  EXPECT_NEAR(solver.normalised()(right), 0.5, 0.005);
  // A one-sided smirk stays one-sided.
  x(FindBlendshape("mouthSmileLeft")) = 0.8;
  x(FindBlendshape("mouthSmileRight")) = 0.0;
  solver.Reset();
  solver.Solve(x, 0.0);
  EXPECT_NEAR(solver.normalised()(left), 0.8, 1e-6);
  EXPECT_NEAR(solver.normalised()(right), 0.0, 1e-6);
}

TEST(ServoMapTest, RateLimitsHoldTheServosToTheirSpeedAndAcceleration) {
  const Head& head = BundledHead();
  const ServoMap& map = head.map;
  FaceSolverOptions options;
  SafetyConfig safety;
  safety.joint_acceleration.default_limit_m_s2 = 20.0;
  safety.joint_acceleration.default_limit_rad_s2 = 150.0;
  SetServoRateLimits(head.spec, *head.model, safety, &options);
  ASSERT_EQ(options.velocity_limits.size(), head.spec.servos.size());
  for (const Servo& servo : head.spec.servos) {
    const Joint& joint = head.model->joint(head.model->FindJoint(servo.joint));
    const auto k = static_cast<size_t>(servo.id);
    EXPECT_EQ(options.velocity_limits[k], joint.velocity_limit) << servo.joint;
    EXPECT_EQ(options.acceleration_limits[k], joint.type == JointType::kPrismatic ? 20.0 : 150.0)
        << servo.joint;
  }
  // A spec naming a joint the model lacks is refused, naming it.
  ServoSpec foreign = head.spec;
  foreign.servos[3].joint = "no_such_joint";
  try {
    SetServoRateLimits(foreign, *head.model, safety, &options);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("no_such_joint"));
  }
  SetServoRateLimits(head.spec, *head.model, safety, &options);
  // Blink hard, snap the jaw open and turn the head, every 5 frames at 60 fps.
  BlendshapeTrack track;
  const int frames = 120;
  track.values = Eigen::MatrixXd::Zero(frames, kNumFaceInputs);
  for (int f = 0; f < frames; ++f) {
    track.times_s.push_back(f / 60.0);
    const bool on = (f / 5) % 2 == 1;
    track.values(f, kBlinkLeftIndex) = on ? 1.0 : 0.0;
    track.values(f, FindBlendshape("jawOpen")) = on ? 1.0 : 0.0;
    track.values(f, kNumBlendshapes) = on ? 0.6 : -0.6;
  }
  const FaceMapResult result = MapFaceTrack(map, track, options);
  bool rate_limited = false;
  for (const SaturationEvent& e : result.events) rate_limited |= e.bound != ServoBound::kRange;
  EXPECT_TRUE(rate_limited);
  const Eigen::MatrixXd& q = result.servos.positions;
  for (int j = 0; j < map.num_servos(); ++j) {
    const double v_max = options.velocity_limits[static_cast<size_t>(j)];
    const double a_max = options.acceleration_limits[static_cast<size_t>(j)];
    for (int f = 1; f < frames; ++f) {
      const double dt =
          track.times_s[static_cast<size_t>(f)] - track.times_s[static_cast<size_t>(f - 1)];
      EXPECT_LE(std::abs(q(f, j) - q(f - 1, j)) / dt, v_max * (1 + 1e-9)) << map.joints[j];
      if (f + 1 < frames) {
        const double a = (q(f + 1, j) - 2 * q(f, j) + q(f - 1, j)) / (dt * dt);
        EXPECT_LE(std::abs(a), a_max * (1 + 1e-9)) << map.joints[j] << " frame " << f;
      }
      EXPECT_GE(q(f, j), map.lower(j));
      EXPECT_LE(q(f, j), map.upper(j));
    }
  }
}

class OrderTest : public FaceFileTest {};

TEST_F(OrderTest, ThePerformanceInAppleEmoTalkAndMediaPipeOrderGivesTheSameServos) {
  const ServoMap& map = BundledHead().map;
  BlendshapeTrack track;
  const int frames = 30;
  track.values = Eigen::MatrixXd::Zero(frames, kNumFaceInputs);
  for (int f = 0; f < frames; ++f) {
    track.times_s.push_back(f / 30.0);
    for (int i = 0; i < kNumBlendshapes; ++i) {
      if (i != kTongueOutIndex) track.values(f, i) = 0.5 + 0.5 * std::sin(0.3 * f + i);
    }
    track.values(f, kNumBlendshapes) = 0.3 * std::sin(0.2 * f);
  }
  const FaceMapResult reference = MapFaceTrack(map, track, {});
  for (BlendshapeOrder order :
       {BlendshapeOrder::kApple, BlendshapeOrder::kEmoTalk, BlendshapeOrder::kMediaPipe}) {
    const std::string name(BlendshapeOrderName(order));
    // Named columns in the producer's order, and unnamed JSON rows read with --order.
    WriteBlendshapeCsv(track, PathOf(name + ".csv"), order);
    std::string rows;
    for (int f = 0; f < frames; ++f) {
      rows += f ? ",[" : "[";
      const std::vector<int>& indices = BlendshapeOrderIndices(order);
      for (size_t k = 0; k < indices.size(); ++k) {
        rows += (k ? "," : "") + std::to_string(indices[k] < 0 ? 0.0 : track.values(f, indices[k]));
      }
      rows += "]";
    }
    std::string head;
    for (int f = 0; f < frames; ++f) {
      head += std::string(f ? "," : "") + "[" + std::to_string(track.values(f, kNumBlendshapes)) +
              ",0,0]";
    }
    WriteText(name + ".json",
              "{\"fps\": 30, \"weights\": [" + rows + "], \"head\": [" + head + "]}");
    BlendshapeReadOptions options;
    options.order = order;
    const BlendshapeTrack from_csv = ReadBlendshapes(PathOf(name + ".csv"));
    const BlendshapeTrack from_json = ReadBlendshapes(PathOf(name + ".json"), options);
    EXPECT_EQ(MapFaceTrack(map, from_csv, {}).servos.positions, reference.servos.positions) << name;
    // std::to_string keeps 6 decimals: the same servos to that precision.
    EXPECT_TRUE(MapFaceTrack(map, from_json, {})
                    .servos.positions.isApprox(reference.servos.positions, 1e-5))
        << name;
    // Read in the wrong order the same numbers make a different face.
    if (order != BlendshapeOrder::kApple) {
      const BlendshapeTrack misread = ReadBlendshapes(PathOf(name + ".json"));
      EXPECT_FALSE(MapFaceTrack(map, misread, {})
                       .servos.positions.isApprox(reference.servos.positions, 1e-3))
          << name;
    }
  }
}

TEST(FaceMetricsTest, LipEmotionAndBlinkSetsAreSeparate) {
  BlendshapeTrack a;
  a.times_s = {0.0, 0.1};
  a.values = Eigen::MatrixXd::Zero(2, kNumFaceInputs);
  BlendshapeTrack b = a;
  b.values(0, FindBlendshape("jawOpen")) = 0.3;
  b.values(0, FindBlendshape("mouthSmileLeft")) = 0.4;  // frame 0 lip error 0.5
  b.values(1, FindBlendshape("browInnerUp")) = 0.6;
  b.values(1, kNumBlendshapes) = 0.8;  // frame 1 emotion error 1.0
  b.values(1, kBlinkLeftIndex) = 0.2;
  b.values(0, kTongueOutIndex) = 0.9;  // in neither set
  const FaceErrors e = CompareFaceTracks(a, b);
  EXPECT_DOUBLE_EQ(e.lse, 0.25);
  EXPECT_DOUBLE_EQ(e.ese, 0.5);
  EXPECT_DOUBLE_EQ(e.blink, 0.1);
  EXPECT_EQ(e.worst_input, "tongueOut");
  EXPECT_DOUBLE_EQ(CompareFaceTracks(a, a).lse, 0.0);
  BlendshapeTrack shorter = a;
  shorter.times_s.pop_back();
  shorter.values.conservativeResize(1, kNumFaceInputs);
  EXPECT_THROW(CompareFaceTracks(a, shorter), std::invalid_argument);
}

}  // namespace
}  // namespace rehearse::core
