// maestro: URIs with daisy-chained device numbers and how the servo table spreads over them.
#include "hardware/maestro/maestro_uri.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rehearse::hardware {
namespace {

using ::testing::HasSubstr;

std::string RefusalOf(const std::string& uri, size_t servos = 25) {
  try {
    (void)MaestroBoardsFor(ParseMaestroUri(uri), uri, servos);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(MaestroUri, OneBoardByDefaultAndDevicesSplitTheTableInOrder) {
  const MaestroUri single = ParseMaestroUri("maestro:/dev/ttyACM0?baud=57600");
  EXPECT_EQ(single.path, "/dev/ttyACM0");
  EXPECT_EQ(single.baud, 57600);
  EXPECT_TRUE(single.devices.empty());
  const std::vector<MaestroBoard> one = MaestroBoardsFor(single, "m", 24);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].device, -1);
  EXPECT_EQ(one[0].count, 24);

  // An even split, the first board one more: 13 + 12.
  const std::vector<MaestroBoard> even =
      MaestroBoardsFor(ParseMaestroUri("maestro:/dev/ttyACM0?devices=12,13"), "m", 25);
  ASSERT_EQ(even.size(), 2u);
  EXPECT_EQ(even[0].device, 12);
  EXPECT_EQ(even[0].first_servo, 0);
  EXPECT_EQ(even[0].count, 13);
  EXPECT_EQ(even[1].device, 13);
  EXPECT_EQ(even[1].first_servo, 13);
  EXPECT_EQ(even[1].count, 12);

  const std::vector<MaestroBoard> given = MaestroBoardsFor(
      ParseMaestroUri("maestro:/dev/ttyACM0?devices=7,0&channels=24,1&baud=9600"), "m", 25);
  ASSERT_EQ(given.size(), 2u);
  EXPECT_EQ(given[0].count, 24);
  EXPECT_EQ(given[1].device, 0);
  EXPECT_EQ(given[1].first_servo, 24);
  EXPECT_EQ(given[1].count, 1);
}

TEST(MaestroUri, RefusesWhatCannotBeWired) {
  EXPECT_THAT(RefusalOf("maestro:/dev/ttyACM0"),
              HasSubstr("at most 24 channels; the servo table has 25 servos"));
  EXPECT_THAT(RefusalOf("maestro:/dev/ttyACM0?devices=12,128"),
              HasSubstr("devices: expected a comma-separated list of integers 0 .. 127, found "
                        "'128'"));
  EXPECT_THAT(RefusalOf("maestro:/dev/ttyACM0?devices=12,,13"), HasSubstr("found ''"));
  EXPECT_THAT(RefusalOf("maestro:/dev/ttyACM0?devices=12,12"), HasSubstr("appears twice"));
  EXPECT_THAT(RefusalOf("maestro:/dev/ttyACM0?devices=12,13&channels=13"),
              HasSubstr("one count per device (2 devices), found 1 counts"));
  EXPECT_THAT(RefusalOf("maestro:/dev/ttyACM0?devices=12,13&channels=12,12"),
              HasSubstr("channels add up to 24 servos, the servo table has 25"));
  EXPECT_THAT(RefusalOf("maestro:/dev/ttyACM0?devices=12,13&channels=25,0"),
              HasSubstr("integers 1 .. 24, found '25'"));
  EXPECT_THAT(RefusalOf("maestro:/dev/ttyACM0?devices=12"),
              HasSubstr("device 12 would drive 25 servos (expected 1 .. 24 per Maestro)"));
  EXPECT_THAT(RefusalOf("maestro:/dev/ttyACM0?devices=1,2,3", 2), HasSubstr("would drive 0"));
  EXPECT_THAT(RefusalOf("maestro:/dev/ttyACM0?chain=2"),
              HasSubstr("known: baud=N, devices=..., channels=..."));
  EXPECT_THAT(RefusalOf("serial:/dev/ttyACM0"), HasSubstr("found scheme 'serial'"));
}

}  // namespace
}  // namespace rehearse::hardware
