#pragma once

#include <string>
#include <string_view>

namespace rehearse::hardware {

/// A serial device named on the command line: `SCHEME:PATH[?baud=N]`.
struct SerialUri {
  std::string scheme;  ///< "serial" (the face board) or "maestro"
  std::string path;    ///< device path, e.g. /dev/ttyACM0
  int baud = 115200;   ///< line speed
};

/// Parses `serial:PATH[?baud=N]` (or another `scheme`, e.g. "maestro"). Throws
/// std::invalid_argument naming the URI, what was expected and what was found: another scheme,
/// an empty path, an unknown query key, a baud that is not a supported number.
SerialUri ParseSerialUri(std::string_view uri, std::string_view scheme = "serial");

}  // namespace rehearse::hardware
