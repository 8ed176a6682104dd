#pragma once

#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace rehearse::hardware {

/// A serial device named on the command line: `SCHEME:PATH[?baud=N]`.
struct SerialUri {
  std::string scheme;  ///< "serial" (the face board) or "maestro"
  std::string path;    ///< device path, e.g. /dev/ttyACM0
  int baud = 115200;   ///< line speed
  /// Query parameters other than baud, in order (only the keys the caller allowed).
  std::vector<std::pair<std::string, std::string>> extra;
};

/// Parses `serial:PATH[?baud=N]` (or another `scheme`, e.g. "maestro"). Throws
/// std::invalid_argument naming the URI, what was expected and what was found: another scheme,
/// an empty path, an unknown query key, a baud that is not a supported number. Keys listed in
/// `extra_keys` (e.g. the Maestro's "devices") are accepted as they are and returned in
/// SerialUri::extra, for the caller to check.
SerialUri ParseSerialUri(std::string_view uri, std::string_view scheme = "serial",
                         std::span<const std::string_view> extra_keys = {});

}  // namespace rehearse::hardware
