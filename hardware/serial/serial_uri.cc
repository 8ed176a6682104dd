#include "hardware/serial/serial_uri.h"

#include <algorithm>
#include <charconv>
#include <stdexcept>

#include "hardware/serial/serial_port.h"

namespace rehearse::hardware {
namespace {

[[noreturn]] void Refuse(std::string_view uri, std::string_view scheme,
                         std::span<const std::string_view> extra_keys, const std::string& what) {
  std::string form = std::string(scheme) + ":PATH[?baud=N]";
  for (const std::string_view key : extra_keys) form += "[&" + std::string(key) + "=...]";
  throw std::invalid_argument("device '" + std::string(uri) + "': expected " + form + ", " + what);
}

}  // namespace

SerialUri ParseSerialUri(std::string_view uri, std::string_view scheme,
                         std::span<const std::string_view> extra_keys) {
  SerialUri result;
  const std::string prefix = std::string(scheme) + ":";
  if (uri.substr(0, prefix.size()) != prefix) {
    const size_t colon = uri.find(':');
    Refuse(uri, scheme, extra_keys,
           colon == std::string_view::npos
               ? std::string("found no scheme")
               : "found scheme '" + std::string(uri.substr(0, colon)) + "'");
  }
  result.scheme = std::string(scheme);
  std::string_view rest = uri.substr(prefix.size());
  const size_t query = rest.find('?');
  result.path = std::string(rest.substr(0, query));
  if (result.path.empty()) Refuse(uri, scheme, extra_keys, "found an empty path");
  if (query == std::string_view::npos) return result;
  std::string_view params = rest.substr(query + 1);
  while (!params.empty()) {
    const size_t amp = params.find('&');
    const std::string_view param = params.substr(0, amp);
    params = amp == std::string_view::npos ? std::string_view() : params.substr(amp + 1);
    const size_t eq = param.find('=');
    const std::string_view key = param.substr(0, eq);
    const bool extra = std::find(extra_keys.begin(), extra_keys.end(), key) != extra_keys.end();
    if ((key != "baud" && !extra) || eq == std::string_view::npos) {
      std::string known = "baud=N";
      for (const std::string_view k : extra_keys) known += ", " + std::string(k) + "=...";
      Refuse(uri, scheme, extra_keys,
             "found parameter '" + std::string(param) + "' (known: " + known + ")");
    }
    const std::string_view value = param.substr(eq + 1);
    if (extra) {
      result.extra.emplace_back(std::string(key), std::string(value));
      continue;
    }
    int baud = 0;
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), baud);
    if (ec != std::errc() || end != value.data() + value.size() || !IsSupportedBaud(baud)) {
      Refuse(uri, scheme, extra_keys,
             "found baud '" + std::string(value) +
                 "' (supported: 1200, 2400, ..., 115200, 230400, ..., 4000000)");
    }
    result.baud = baud;
  }
  return result;
}

}  // namespace rehearse::hardware
