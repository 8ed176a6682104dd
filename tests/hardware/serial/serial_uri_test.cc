// serial:PATH[?baud=N] and maestro:PATH[?baud=N]: accepted forms and refused ones.
#include "hardware/serial/serial_uri.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rehearse::hardware {
namespace {

using ::testing::HasSubstr;

std::string Refusal(std::string_view uri, std::string_view scheme = "serial") {
  try {
    (void)ParseSerialUri(uri, scheme);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SerialUri, AcceptsAPathAndAnOptionalBaud) {
  SerialUri uri = ParseSerialUri("serial:/dev/ttyACM0");
  EXPECT_EQ(uri.scheme, "serial");
  EXPECT_EQ(uri.path, "/dev/ttyACM0");
  EXPECT_EQ(uri.baud, 115200);
  uri = ParseSerialUri("serial:/dev/serial/by-id/usb-STM32_face-if00?baud=230400");
  EXPECT_EQ(uri.path, "/dev/serial/by-id/usb-STM32_face-if00");
  EXPECT_EQ(uri.baud, 230400);
  uri = ParseSerialUri("maestro:/dev/ttyACM1?baud=9600", "maestro");
  EXPECT_EQ(uri.scheme, "maestro");
  EXPECT_EQ(uri.baud, 9600);
}

TEST(SerialUri, RefusesOtherSchemesEmptyPathsAndBadParameters) {
  EXPECT_THAT(Refusal("udp://127.0.0.1:9000"),
              HasSubstr("expected serial:PATH[?baud=N], found scheme 'udp'"));
  EXPECT_THAT(Refusal("/dev/ttyACM0"), HasSubstr("found no scheme"));
  EXPECT_THAT(Refusal("serial:"), HasSubstr("found an empty path"));
  EXPECT_THAT(Refusal("serial:?baud=9600"), HasSubstr("found an empty path"));
  EXPECT_THAT(Refusal("serial:/dev/x?baud=fast"), HasSubstr("found baud 'fast'"));
  EXPECT_THAT(Refusal("serial:/dev/x?baud=115200x"), HasSubstr("found baud '115200x'"));
  EXPECT_THAT(Refusal("serial:/dev/x?baud=12345"), HasSubstr("found baud '12345'"));
  EXPECT_THAT(Refusal("serial:/dev/x?parity=even"), HasSubstr("found parameter 'parity=even'"));
  EXPECT_THAT(Refusal("serial:/dev/x?baud"), HasSubstr("found parameter 'baud'"));
  EXPECT_THAT(Refusal("serial:/dev/x", "maestro"), HasSubstr("expected maestro:PATH"));
}

}  // namespace
}  // namespace rehearse::hardware
