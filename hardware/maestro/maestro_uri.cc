#include "hardware/maestro/maestro_uri.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <stdexcept>

#include "hardware/serial/serial_uri.h"

namespace rehearse::hardware {
namespace {

constexpr int kChannelsPerBoard = 24;

// A comma-separated list of integers in [lo, hi]; throws naming the URI and the key.
std::vector<int> ParseList(std::string_view uri, const std::string& key, const std::string& value,
                           int lo, int hi) {
  std::vector<int> out;
  size_t start = 0;
  while (true) {
    const size_t comma = value.find(',', start);
    const std::string item =
        value.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    int n = 0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), n);
    if (item.empty() || ec != std::errc() || end != item.data() + item.size() || n < lo || n > hi) {
      throw std::invalid_argument("device '" + std::string(uri) + "': " + key +
                                  ": expected a comma-separated list of integers " +
                                  std::to_string(lo) + " .. " + std::to_string(hi) + ", found '" +
                                  item + "'");
    }
    out.push_back(n);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

MaestroUri ParseMaestroUri(std::string_view uri) {
  static constexpr std::array<std::string_view, 2> kKeys = {"devices", "channels"};
  const SerialUri serial = ParseSerialUri(uri, "maestro", kKeys);
  MaestroUri result;
  result.path = serial.path;
  result.baud = serial.baud;
  for (const auto& [key, value] : serial.extra) {
    if (key == "devices") {
      result.devices = ParseList(uri, key, value, 0, 127);
    } else {
      result.channels = ParseList(uri, key, value, 1, kChannelsPerBoard);
    }
  }
  for (size_t i = 0; i < result.devices.size(); ++i) {
    for (size_t j = i + 1; j < result.devices.size(); ++j) {
      if (result.devices[i] == result.devices[j]) {
        throw std::invalid_argument("device '" + std::string(uri) + "': devices: device number " +
                                    std::to_string(result.devices[i]) +
                                    " appears twice (each Maestro on the line needs its own)");
      }
    }
  }
  if (!result.channels.empty() && result.channels.size() != result.devices.size()) {
    throw std::invalid_argument("device '" + std::string(uri) +
                                "': channels: expected one count per device (" +
                                std::to_string(result.devices.size()) + " devices), found " +
                                std::to_string(result.channels.size()) + " counts");
  }
  return result;
}

std::vector<MaestroBoard> MaestroBoardsFor(const MaestroUri& uri, const std::string& uri_text,
                                           size_t servo_count) {
  std::vector<MaestroBoard> boards;
  if (uri.devices.empty()) {
    if (servo_count == 0 || servo_count > static_cast<size_t>(kChannelsPerBoard)) {
      throw std::invalid_argument(uri_text + ": a Maestro has at most " +
                                  std::to_string(kChannelsPerBoard) +
                                  " channels; the servo table has " + std::to_string(servo_count) +
                                  " servos (daisy-chain several with ?devices=D1,D2,...)");
    }
    boards.push_back({-1, 0, static_cast<int>(servo_count)});
    return boards;
  }
  const size_t n = uri.devices.size();
  std::vector<int> counts = uri.channels;
  if (counts.empty()) {
    for (size_t k = 0; k < n; ++k)
      counts.push_back(static_cast<int>(servo_count / n + (k < servo_count % n ? 1 : 0)));
  }
  int total = 0;
  for (size_t k = 0; k < n; ++k) {
    if (counts[k] < 1 || counts[k] > kChannelsPerBoard) {
      throw std::invalid_argument(uri_text + ": device " + std::to_string(uri.devices[k]) +
                                  " would drive " + std::to_string(counts[k]) +
                                  " servos (expected 1 .. " + std::to_string(kChannelsPerBoard) +
                                  " per Maestro)");
    }
    boards.push_back({uri.devices[k], total, counts[k]});
    total += counts[k];
  }
  if (static_cast<size_t>(total) != servo_count) {
    throw std::invalid_argument(uri_text + ": channels add up to " + std::to_string(total) +
                                " servos, the servo table has " + std::to_string(servo_count));
  }
  return boards;
}

}  // namespace rehearse::hardware
