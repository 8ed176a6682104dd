#include "hardware/serial/serial_uri.h"

#include <charconv>
#include <stdexcept>

#include "hardware/serial/serial_port.h"

namespace rehearse::hardware {
namespace {

[[noreturn]] void Refuse(std::string_view uri, std::string_view scheme, const std::string& what) {
  throw std::invalid_argument("device '" + std::string(uri) + "': expected " + std::string(scheme) +
                              ":PATH[?baud=N], " + what);
}

}  // namespace

SerialUri ParseSerialUri(std::string_view uri, std::string_view scheme) {
  SerialUri result;
  const std::string prefix = std::string(scheme) + ":";
  if (uri.substr(0, prefix.size()) != prefix) {
    const size_t colon = uri.find(':');
    Refuse(uri, scheme,
           colon == std::string_view::npos
               ? std::string("found no scheme")
               : "found scheme '" + std::string(uri.substr(0, colon)) + "'");
  }
  result.scheme = std::string(scheme);
  std::string_view rest = uri.substr(prefix.size());
  const size_t query = rest.find('?');
  result.path = std::string(rest.substr(0, query));
  if (result.path.empty()) Refuse(uri, scheme, "found an empty path");
  if (query == std::string_view::npos) return result;
  std::string_view params = rest.substr(query + 1);
  while (!params.empty()) {
    const size_t amp = params.find('&');
    const std::string_view param = params.substr(0, amp);
    params = amp == std::string_view::npos ? std::string_view() : params.substr(amp + 1);
    const size_t eq = param.find('=');
    const std::string_view key = param.substr(0, eq);
    if (key != "baud" || eq == std::string_view::npos) {
      Refuse(uri, scheme, "found parameter '" + std::string(param) + "' (known: baud=N)");
    }
    const std::string_view value = param.substr(eq + 1);
    int baud = 0;
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), baud);
    if (ec != std::errc() || end != value.data() + value.size() || !IsSupportedBaud(baud)) {
      Refuse(uri, scheme,
             "found baud '" + std::string(value) +
                 "' (supported: 1200, 2400, ..., 115200, 230400, ..., 4000000)");
    }
    result.baud = baud;
  }
  return result;
}

}  // namespace rehearse::hardware
