#include "core/face/blendshape_track.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/core/face/face_fixture.h"

namespace rehearse::core {
namespace {

using ::testing::HasSubstr;

// A Live Link Face header with the 52 names in Apple's order and the head angles.
std::string LiveLinkHeader(const std::string& count_column = "BlendShapeCount") {
  std::string header = "Timecode," + count_column;
  for (std::string_view name : kArkitNames) header += "," + PascalCase(name);
  return header + ",HeadYaw,HeadPitch,HeadRoll\n";
}

// One Live Link Face row: every blendshape at `value`, head yaw 0.1 rad.
std::string LiveLinkRow(const std::string& timecode, const std::string& value = "0.25") {
  std::string row = timecode + ",61";
  for (int i = 0; i < kNumBlendshapes; ++i) row += "," + value;
  return row + ",0.1,0,0\n";
}

BlendshapeTrack SampleTrack() {
  BlendshapeTrack track;
  track.times_s = {0.0, 1.0 / 60.0, 2.0 / 60.0, 1.5};
  track.values = Eigen::MatrixXd::Zero(4, kNumFaceInputs);
  for (int f = 0; f < 4; ++f) {
    for (int i = 0; i < kNumBlendshapes; ++i)
      track.values(f, i) = std::fmod(0.013 * (i + 7 * f), 1.0);
    track.values(f, kNumBlendshapes) = 0.05 * f;
    track.values(f, kNumBlendshapes + 2) = -0.02 * f;
  }
  return track;
}

class BlendshapeTrackTest : public FaceFileTest {};

TEST_F(BlendshapeTrackTest, ReadsLiveLinkFaceCsvWithTimecodes) {
  const std::string path =
      WriteText("take.csv", LiveLinkHeader() + LiveLinkRow("10:30:59:58.000") +
                                LiveLinkRow("10:30:59:59.500") + LiveLinkRow("10:31:00:01.000"));
  const BlendshapeTrack track = ReadLiveLinkFaceCsv(path);
  ASSERT_EQ(track.num_frames(), 3);
  EXPECT_DOUBLE_EQ(track.times_s[0], 0.0);
  EXPECT_NEAR(track.times_s[1], 1.5 / 60.0, 1e-9);
  EXPECT_NEAR(track.times_s[2], 3.0 / 60.0, 1e-9);
  EXPECT_DOUBLE_EQ(track.values(1, FindBlendshape("jawOpen")), 0.25);
  EXPECT_DOUBLE_EQ(track.values(2, kNumBlendshapes), 0.1);
  EXPECT_TRUE(track.missing.empty() || track.missing.size() == 0u);
}

TEST_F(BlendshapeTrackTest, DetectsTheTimecodeRateFromTheLargestFrameField) {
  BlendshapeReadOptions detect;
  detect.timecode_fps = kDetectTimecodeFps;
  // Frame fields up to 29: 30 fps (not 24, which has no frame 29; not 60).
  const std::string thirty =
      WriteText("thirty.csv", LiveLinkHeader() + LiveLinkRow("00:00:00:00.000") +
                                  LiveLinkRow("00:00:00:29.000") + LiveLinkRow("00:00:01:15.000"));
  const BlendshapeTrack a = ReadLiveLinkFaceCsv(thirty, detect);
  EXPECT_DOUBLE_EQ(a.timecode_fps, 30.0);
  EXPECT_NEAR(a.times_s[1], 29.0 / 30.0, 1e-9);
  EXPECT_NEAR(a.times_s[2], 1.5, 1e-9);
  // Frame fields up to 10: 24 fps, the smallest usual rate.
  const std::string low = WriteText("low.csv", LiveLinkHeader() + LiveLinkRow("00:00:00:00.000") +
                                                   LiveLinkRow("00:00:00:10.000"));
  EXPECT_DOUBLE_EQ(ReadBlendshapes(low, detect).timecode_fps, 24.0);
  // Given a rate, the reader keeps it; other formats have none.
  EXPECT_DOUBLE_EQ(ReadLiveLinkFaceCsv(low).timecode_fps, 60.0);
  const std::string plain = WriteText("plain.csv", "time,jawOpen\n0,0.1\n0.5,0.2\n");
  EXPECT_DOUBLE_EQ(ReadBlendshapes(plain, detect).timecode_fps, 0.0);
  // A frame field no usual rate holds is refused with its line.
  const std::string beyond =
      WriteText("beyond.csv", LiveLinkHeader() + LiveLinkRow("00:00:00:75.000"));
  try {
    (void)ReadLiveLinkFaceCsv(beyond, detect);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("beyond.csv:2:1"));
  }
  BlendshapeReadOptions negative;
  negative.timecode_fps = -30;
  EXPECT_THROW((void)ReadLiveLinkFaceCsv(low, negative), std::invalid_argument);
}

TEST_F(BlendshapeTrackTest, AcceptsBothCountSpellingsAndAnyHeaderCase) {
  std::string header = LiveLinkHeader("BlendshapeCount");
  for (char& c : header) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const std::string path = WriteText("lower.csv", header + LiveLinkRow("00:00:00:00.000"));
  EXPECT_EQ(ReadBlendshapes(path).num_frames(), 1);
}

TEST_F(BlendshapeTrackTest, LiveLinkFaceWriteReadsBack) {
  const BlendshapeTrack track = SampleTrack();
  const std::string path = PathOf("out.csv");
  WriteLiveLinkFaceCsv(track, path, 60.0);
  const BlendshapeTrack back = ReadBlendshapes(path);
  ASSERT_EQ(back.num_frames(), track.num_frames());
  for (int f = 0; f < track.num_frames(); ++f) {
    EXPECT_NEAR(back.times_s[static_cast<size_t>(f)], track.times_s[static_cast<size_t>(f)], 1e-4);
  }
  EXPECT_TRUE(back.values.isApprox(track.values, 1e-12));
}

TEST_F(BlendshapeTrackTest, PlainCsvAndJsonReadBackInEveryOrder) {
  const BlendshapeTrack track = SampleTrack();
  for (BlendshapeOrder order :
       {BlendshapeOrder::kApple, BlendshapeOrder::kEmoTalk, BlendshapeOrder::kMediaPipe}) {
    const std::string name(BlendshapeOrderName(order));
    WriteBlendshapeCsv(track, PathOf(name + ".csv"), order);
    WriteBlendshapeJson(track, PathOf(name + ".json"), order);
    Eigen::MatrixXd expected = track.values;
    if (order == BlendshapeOrder::kMediaPipe) expected.col(kTongueOutIndex).setZero();
    for (const std::string& file : {name + ".csv", name + ".json"}) {
      const BlendshapeTrack back = ReadBlendshapes(PathOf(file));
      EXPECT_EQ(back.times_s, track.times_s) << file;
      EXPECT_EQ(back.values, expected) << file;
      EXPECT_EQ(back.missing.size(), order == BlendshapeOrder::kMediaPipe ? 1u : 0u) << file;
    }
  }
}

TEST_F(BlendshapeTrackTest, PositionalJsonFollowsTheOrderItNames) {
  // browDownLeft is the first EmoTalk name; eyeBlinkLeft the first Apple one.
  std::string row = "[0.5";
  for (int i = 1; i < 52; ++i) row += ",0";
  row += "]";
  const std::string emotalk =
      WriteText("e.json", "{\"fps\": 30, \"order\": \"emotalk\", \"weights\": [" + row + "]}");
  EXPECT_DOUBLE_EQ(ReadBlendshapes(emotalk).values(0, FindBlendshape("browDownLeft")), 0.5);
  const std::string unnamed = WriteText("u.json", "{\"fps\": 30, \"weights\": [" + row + "]}");
  BlendshapeReadOptions options;
  EXPECT_DOUBLE_EQ(ReadBlendshapes(unnamed, options).values(0, 0), 0.5);
  options.order = BlendshapeOrder::kEmoTalk;
  EXPECT_DOUBLE_EQ(ReadBlendshapes(unnamed, options).values(0, FindBlendshape("browDownLeft")),
                   0.5);
}

TEST_F(BlendshapeTrackTest, MalformedLiveLinkFilesAreRefusedWithTheLine) {
  const std::string header = LiveLinkHeader();
  struct Case {
    std::string name, contents, message;
  };
  std::string unknown = header;
  unknown.replace(unknown.find("EyeBlinkLeft"), 12, "EyeBlinkLft");
  std::string nan_row = LiveLinkRow("00:00:00:01.000");
  nan_row.replace(nan_row.find(",0.25"), 5, ",nan");
  const Case cases[] = {
      {"unknown.csv", unknown + LiveLinkRow("00:00:00:00.000"),
       ":1:3: unknown column 'EyeBlinkLft'"},
      {"range.csv", header + LiveLinkRow("00:00:00:00.000") + LiveLinkRow("00:00:00:01.000", "1.5"),
       ":3:3: column 'EyeBlinkLeft': expected a coefficient in [0, 1]"},
      {"negative.csv", header + LiveLinkRow("00:00:00:00.000", "-0.1"),
       ":2:3: column 'EyeBlinkLeft': expected a coefficient"},
      {"nan.csv", header + LiveLinkRow("00:00:00:00.000") + nan_row,
       ":3:3: column 'EyeBlinkLeft': expected a finite number, found 'nan'"},
      {"timecode.csv", header + LiveLinkRow("00:00:00:00.000") + LiveLinkRow("00:00:61:00.000"),
       ":3:1: expected a timecode HH:MM:SS:FF.mmm"},
      {"frames.csv", header + LiveLinkRow("00:00:00:60.000"), ":2:1: expected a timecode"},
      {"garbled.csv", header + LiveLinkRow("12:3x:00:00.000"), ":2:1: expected a timecode"},
      {"backwards.csv", header + LiveLinkRow("00:00:01:00.000") + LiveLinkRow("00:00:00:59.000"),
       ":3:1: time must increase"},
      {"ragged.csv", header + LiveLinkRow("00:00:00:00.000") + "00:00:00:01.000,61,0.1\n",
       ":3: expected 57 cells like the header, found 3"},
      {"duplicate.csv",
       header.substr(0, header.size() - 1) + ",JawOpen\n" + LiveLinkRow("00:00:00:00.000"),
       ":1:58: duplicate column 'JawOpen'"},
      {"count.csv", header + "00:00:00:00.000,x" + LiveLinkRow("").substr(3),
       ":2:2: expected a whole BlendShapeCount"},
      {"missing.csv", "Timecode,BlendShapeCount,EyeBlinkLeft\n00:00:00:00.000,61,0.1\n",
       ":1:1: header lacks 51 of the 52 blendshapes"},
      {"header_only.csv", header, ":1: header only: no frames"},
  };
  for (const Case& c : cases) {
    const std::string path = WriteText(c.name, c.contents);
    EXPECT_THAT(ErrorOf([&] { ReadBlendshapes(path); }), HasSubstr(c.name + c.message)) << c.name;
  }
}

TEST_F(BlendshapeTrackTest, ValuesJustOutsideTheUnitIntervalAreClampedWithinTolerance) {
  const std::string path =
      WriteText("edge.csv", "time,jawOpen,eyeBlinkLeft\n0,1.01,-0.01\n0.1,0.5,0.5\n");
  const BlendshapeTrack track = ReadBlendshapes(path);
  EXPECT_DOUBLE_EQ(track.values(0, FindBlendshape("jawOpen")), 1.0);
  EXPECT_DOUBLE_EQ(track.values(0, 0), 0.0);
  EXPECT_EQ(track.missing.size(), static_cast<size_t>(kNumFaceInputs - 2));
}

TEST_F(BlendshapeTrackTest, MalformedPlainCsvAndJsonAreRefused) {
  struct Case {
    std::string name, contents, message;
  };
  const Case cases[] = {
      {"first.csv", "t,jawOpen\n0,0.1\n", ":1:1: expected 'time' as the first column"},
      {"name.csv", "time,jawOpen,smile\n0,0.1,0.2\n", ":1:3: unknown column 'smile'"},
      {"eye.csv", "time,LeftEyeYaw\n0,0.1\n", ":1:2: eye angle column"},
      {"cell.csv", "time,jawOpen\n0,0.1\n0.1,abc\n", ":3:2: column 'jawOpen': expected a finite"},
      {"head.csv", "time,headYaw\n0,4\n", ":2:2: column 'headYaw': expected a head angle"},
      {"time.csv", "time,jawOpen\n0,0.1\n0,0.2\n", ":3:1: time must increase"},
      {"key.json", "{\"fps\": 30, \"weights\": [[0.1]], \"wieghts\": 1}",
       ": unknown key 'wieghts'"},
      {"row.json", "{\"fps\": 30, \"weights\": [[0.1, 0.2]]}",
       ": weights[0]: expected an array of 52 numbers, found 2 values"},
      {"value.json", "{\"fps\": 30, \"names\": [\"jawOpen\"], \"weights\": [[0.1], [2]]}",
       ": weights[1][0] (jawOpen): expected a coefficient in [0, 1]"},
      {"unknown.json", "{\"fps\": 30, \"names\": [\"jawOpn\"], \"weights\": [[0.1]]}",
       ": names[0]: unknown blendshape 'jawOpn'"},
      {"order.json", "{\"fps\": 30, \"order\": \"abc\", \"weights\": [[0.1]]}",
       ": order: unknown blendshape order 'abc'"},
      {"times.json", "{\"times\": [0, 0], \"names\": [\"jawOpen\"], \"weights\": [[0.1], [0.2]]}",
       ": times[1]: time must increase"},
      {"syntax.json", "{\"fps\": 30,", ": not valid JSON"},
  };
  for (const Case& c : cases) {
    const std::string path = WriteText(c.name, c.contents);
    EXPECT_THAT(ErrorOf([&] { ReadBlendshapes(path); }), HasSubstr(c.name + c.message)) << c.name;
  }
  EXPECT_THAT(ErrorOf([&] { ReadBlendshapes(PathOf("take.txt")); }), HasSubstr("extension"));
  EXPECT_THAT(ErrorOf([&] { ReadBlendshapes(PathOf("absent.csv")); }), HasSubstr("cannot open"));
}

}  // namespace
}  // namespace rehearse::core
