#include "sim/video/render_video.h"

#include <filesystem>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "sim/video/media_probe.h"
#include "tests/sim/render/humanoid_scene.h"

namespace rehearse::sim {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 160;
constexpr int kHeight = 120;
constexpr int kFrames = 24;

fs::path TestDir() {
  const fs::path dir = fs::path(::testing::TempDir()) / "render_video_test" /
                       ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

RenderOptions SmallFrames() {
  RenderOptions options;
  options.width = kWidth;
  options.height = kHeight;
  return options;
}

VideoOptions SmallVideo() {
  VideoOptions options;
  options.width = kWidth;
  options.height = kHeight;
  options.fps = 24;
  return options;
}

// The known humanoid pose turning its head a little more each frame, with the time shown.
FrameContent MovingRobot(int frame, double time_s) {
  FrameContent content;
  SceneRobot robot = testing::KnownPose();
  const int k = robot.model->FindPosition("head_yaw_joint");
  robot.q[k] = -0.6 + 0.05 * frame;
  content.scene.push_back(robot);
  content.overlay.time_s = time_s;
  return content;
}

Camera FrontCamera() {
  Camera camera;
  camera.p_world_eye = {3.0, 0.0, 1.0};
  camera.p_world_target = {0.0, 0.0, 0.8};
  return camera;
}

std::vector<Image> Encode(const fs::path& path, const RenderVideoOptions& schedule,
                          std::vector<int>* progress = nullptr) {
  Renderer renderer(SmallFrames());
  VideoWriter writer(path.string(), SmallVideo());
  const RenderVideoStats stats = RenderVideo(
      MovingRobot, kFrames, FrontCamera(), &renderer, &writer,
      [&](int done, int total) {
        EXPECT_EQ(total, kFrames);
        if (progress != nullptr) progress->push_back(done);
      },
      schedule);
  EXPECT_EQ(stats.frames, kFrames);
  EXPECT_GT(stats.render_s, 0.0);
  EXPECT_GT(stats.encode_s, 0.0);
  EXPECT_GE(stats.total_s, stats.render_s);
  return DecodeVideoFrames(path.string(), 2 * kFrames);
}

TEST(RenderVideoTest, PipelinedVideoIsTheSequentialVideoFrameForFrame) {
  const fs::path dir = TestDir();
  RenderVideoOptions sequential;
  sequential.pipelined = false;
  std::vector<int> progress;
  const std::vector<Image> a = Encode(dir / "sequential.mp4", sequential);
  const std::vector<Image> b = Encode(dir / "pipelined.mp4", RenderVideoOptions{}, &progress);
  ASSERT_EQ(a.size(), static_cast<size_t>(kFrames));
  ASSERT_EQ(b.size(), a.size());
  for (size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].rgba, b[k].rgba) << "frame " << k;
  // Frames differ from each other (the head turns), so a reordering would show above.
  EXPECT_NE(a.front().rgba, a.back().rgba);
  // Progress rises to the total and never goes back.
  ASSERT_FALSE(progress.empty());
  EXPECT_EQ(progress.back(), kFrames);
  for (size_t i = 1; i < progress.size(); ++i) EXPECT_GT(progress[i], progress[i - 1]);
}

TEST(RenderVideoTest, AOneFrameQueueStillKeepsEveryFrame) {
  RenderVideoOptions schedule;
  schedule.queue_frames = 1;
  EXPECT_EQ(Encode(TestDir() / "queue1.mp4", schedule).size(), static_cast<size_t>(kFrames));
}

TEST(RenderVideoTest, AFailingSourceStopsTheEncoderAndLeavesNoVideo) {
  const fs::path path = TestDir() / "broken.mp4";
  for (const bool pipelined : {false, true}) {
    Renderer renderer(SmallFrames());
    {
      VideoWriter writer(path.string(), SmallVideo());
      RenderVideoOptions schedule;
      schedule.pipelined = pipelined;
      const FrameSource failing = [](int frame, double time_s) {
        if (frame == 7) throw std::runtime_error("frame 7 has no pose");
        return MovingRobot(frame, time_s);
      };
      try {
        (void)RenderVideo(failing, kFrames, FrontCamera(), &renderer, &writer, {}, schedule);
        ADD_FAILURE() << "no exception";
      } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "frame 7 has no pose");
      }
    }
    EXPECT_FALSE(fs::exists(path)) << "pipelined " << pipelined;
  }
}

TEST(RenderVideoTest, AFailingEncoderStopsTheRenderLoop) {
  Renderer renderer(SmallFrames());
  VideoWriter writer((TestDir() / "finished.mp4").string(), SmallVideo());
  writer.Finish();  // every further frame is refused
  int rendered = 0;
  const FrameSource counting = [&](int frame, double time_s) {
    ++rendered;
    return MovingRobot(frame, time_s);
  };
  EXPECT_THROW((void)RenderVideo(counting, 1000, FrontCamera(), &renderer, &writer, {},
                                 RenderVideoOptions{}),
               std::runtime_error);
  // The render loop noticed within the queue's length, not after all 1000 frames.
  EXPECT_LT(rendered, 10);
}

TEST(RenderVideoTest, RefusesMismatchedSizesAndAnEmptyQueue) {
  Renderer renderer(SmallFrames());
  VideoOptions other = SmallVideo();
  other.width = 320;
  VideoWriter wrong((TestDir() / "wrong.mp4").string(), other);
  EXPECT_THROW((void)RenderVideo(MovingRobot, 2, FrontCamera(), &renderer, &wrong),
               std::invalid_argument);
  VideoWriter right((TestDir() / "right.mp4").string(), SmallVideo());
  RenderVideoOptions schedule;
  schedule.queue_frames = 0;
  EXPECT_THROW((void)RenderVideo(MovingRobot, 2, FrontCamera(), &renderer, &right, {}, schedule),
               std::invalid_argument);
}

}  // namespace
}  // namespace rehearse::sim
