#include "core/face/blendshape_track.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include <nlohmann/json.hpp>

#include "core/common/atomic_file.h"

namespace rehearse::core {
namespace {

using Json = nlohmann::json;

constexpr double kPi = 3.14159265358979323846;
constexpr std::array<std::string_view, 6> kEyeAngleNames = {
    "LeftEyeYaw", "LeftEyePitch", "LeftEyeRoll", "RightEyeYaw", "RightEyePitch", "RightEyeRoll"};

[[noreturn]] void Fail(const std::string& message) { throw std::runtime_error(message); }

std::string Quoted(std::string_view text) {
  constexpr size_t kMax = 40;
  if (text.size() > kMax) return "'" + std::string(text.substr(0, kMax)) + "...'";
  return "'" + std::string(text) + "'";
}

std::string FormatDouble(double value) {
  std::array<char, 32> buffer;
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

std::string_view Trim(std::string_view text) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

bool EqualsIgnoringCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

std::string ReadWholeFile(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                       &std::fclose);
  if (file == nullptr) Fail(path + ": cannot open: " + std::strerror(errno));
  std::string text;
  std::array<char, 1 << 16> buffer;
  size_t count = 0;
  while ((count = std::fread(buffer.data(), 1, buffer.size(), file.get())) > 0) {
    text.append(buffer.data(), count);
  }
  if (std::ferror(file.get()) != 0) Fail(path + ": cannot read: " + std::strerror(errno));
  return text;
}

/// Parses the whole cell as a finite double; false otherwise.
bool ParseNumber(std::string_view cell, double* value) {
  if (cell.size() > 1 && cell.front() == '+' && cell[1] != '-') cell.remove_prefix(1);
  if (cell.empty()) return false;
  const char* end = cell.data() + cell.size();
  const auto [ptr, error] = std::from_chars(cell.data(), end, *value);
  return ptr == end && error == std::errc() && std::isfinite(*value);
}

/// One CSV line split into trimmed cells, with its 1-based line number.
struct CsvRow {
  int line = 0;
  std::vector<std::string_view> cells;
};

/// Splits a CSV text into rows, skipping blank lines and `#` comments and a UTF-8 BOM.
std::vector<CsvRow> SplitCsv(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::vector<CsvRow> rows;
  int line = 0;
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    ++line;
    const std::string_view content = Trim(text.substr(start, end - start));
    if (!content.empty() && content.front() != '#') {
      CsvRow row;
      row.line = line;
      size_t cell_start = 0;
      while (true) {
        const size_t comma = content.find(',', cell_start);
        row.cells.push_back(
            Trim(content.substr(cell_start, comma == std::string_view::npos ? std::string_view::npos
                                                                            : comma - cell_start)));
        if (comma == std::string_view::npos) break;
        cell_start = comma + 1;
      }
      rows.push_back(std::move(row));
    }
    if (end == text.size()) break;
    start = end + 1;
  }
  return rows;
}

/// Where a cell is: "FILE:LINE:COLUMN".
std::string At(const std::string& path, int line, size_t column) {
  return path + ":" + std::to_string(line) + ":" + std::to_string(column + 1);
}

/// Checks a coefficient (face input index `input`) and stores it, clamped into [0, 1].
/// Returns the problem, or an empty string.
std::string StoreValue(int input, double value, double tolerance, double* out) {
  if (input < kNumBlendshapes) {
    if (value < -tolerance || value > 1.0 + tolerance) {
      return "expected a coefficient in [0, 1] (tolerance " + FormatDouble(tolerance) +
             "), found " + FormatDouble(value);
    }
    *out = std::clamp(value, 0.0, 1.0);
    return "";
  }
  if (std::abs(value) > kPi) {
    return "expected a head angle within ±pi rad, found " + FormatDouble(value);
  }
  *out = value;
  return "";
}

/// What a CSV column holds.
struct Column {
  enum class Kind { kInput, kEye, kIgnored } kind = Kind::kIgnored;
  int index = -1;
};

/// Parses `HH:MM:SS:FF[.fff]` into seconds at `fps`; false on any malformed field.
bool ParseTimecode(std::string_view cell, double fps, double* seconds) {
  std::array<double, 4> fields{};
  size_t start = 0;
  for (size_t f = 0; f < 4; ++f) {
    const size_t colon = cell.find(':', start);
    if ((f < 3) == (colon == std::string_view::npos)) return false;
    const std::string_view text = cell.substr(
        start, colon == std::string_view::npos ? std::string_view::npos : colon - start);
    if (text.empty() || text.size() > (f == 3 ? 16 : 2)) return false;
    for (char c : text) {
      if (!(std::isdigit(static_cast<unsigned char>(c)) || (f == 3 && c == '.'))) return false;
    }
    if (f < 3 && text.size() != 2) return false;
    if (!ParseNumber(text, &fields[f])) return false;
    start = colon + 1;
  }
  if (fields[0] > 23 || fields[1] > 59 || fields[2] > 59 || fields[3] >= fps) return false;
  *seconds = fields[0] * 3600.0 + fields[1] * 60.0 + fields[2] + fields[3] / fps;
  return true;
}

/// The shared body of both CSV readers. `live_link`: first two columns Timecode and
/// BlendShapeCount, all 52 blendshapes required.
BlendshapeTrack ReadCsv(const std::string& path, const BlendshapeReadOptions& options,
                        bool live_link) {
  const std::string text = ReadWholeFile(path);
  const std::vector<CsvRow> rows = SplitCsv(text);
  if (rows.empty()) Fail(path + ": empty file: expected a header line");
  const CsvRow& header = rows.front();
  const size_t first_data_column = live_link ? 2 : 1;
  if (live_link) {
    if (header.cells.size() < 2 || !EqualsIgnoringCase(header.cells[0], "Timecode")) {
      Fail(At(path, header.line, 0) + ": expected 'Timecode' as the first column, found " +
           Quoted(header.cells[0]));
    }
    if (!EqualsIgnoringCase(header.cells[1], "BlendShapeCount")) {
      Fail(At(path, header.line, 1) +
           ": expected 'BlendShapeCount' (or 'BlendshapeCount') as the second column, found " +
           Quoted(header.cells[1]));
    }
  } else if (!EqualsIgnoringCase(header.cells[0], "time")) {
    Fail(At(path, header.line, 0) + ": expected 'time' as the first column, found " +
         Quoted(header.cells[0]));
  }
  std::vector<Column> columns(header.cells.size());
  std::vector<int> seen_at(kNumFaceInputs + kEyeAngleNames.size(), -1);
  for (size_t c = first_data_column; c < header.cells.size(); ++c) {
    const std::string_view name = header.cells[c];
    Column& column = columns[c];
    if (const int input = FindFaceInput(name); input >= 0) {
      column = {Column::Kind::kInput, input};
    } else if (!live_link && EqualsIgnoringCase(name, "_neutral")) {
      column = {Column::Kind::kIgnored, -1};
      continue;
    } else {
      const auto eye =
          std::find_if(kEyeAngleNames.begin(), kEyeAngleNames.end(),
                       [&](std::string_view e) { return EqualsIgnoringCase(e, name); });
      if (eye == kEyeAngleNames.end()) {
        Fail(At(path, header.line, c) + ": unknown column " + Quoted(name) +
             " (expected an ARKit blendshape name such as 'EyeBlinkLeft', a head angle "
             "HeadYaw/HeadPitch/HeadRoll" +
             std::string(live_link ? " or an eye angle such as 'LeftEyeYaw'" : "") + ")");
      }
      if (!live_link) {
        Fail(At(path, header.line, c) + ": eye angle column " + Quoted(name) +
             " belongs in a Live Link Face file (first column 'Timecode')");
      }
      column = {Column::Kind::kEye, static_cast<int>(eye - kEyeAngleNames.begin())};
    }
    const size_t key = column.kind == Column::Kind::kInput
                           ? static_cast<size_t>(column.index)
                           : static_cast<size_t>(kNumFaceInputs + column.index);
    if (seen_at[key] >= 0) {
      Fail(At(path, header.line, c) + ": duplicate column " + Quoted(name) + " (also column " +
           std::to_string(seen_at[key] + 1) + ")");
    }
    seen_at[key] = static_cast<int>(c);
  }
  BlendshapeTrack track;
  track.source = path;
  bool has_eyes = false;
  for (size_t e = 0; e < kEyeAngleNames.size(); ++e) has_eyes |= seen_at[kNumFaceInputs + e] >= 0;
  std::vector<std::string> missing_blendshapes;
  for (int i = 0; i < kNumFaceInputs; ++i) {
    if (seen_at[static_cast<size_t>(i)] >= 0) continue;
    track.missing.emplace_back(FaceInputName(i));
    if (i < kNumBlendshapes) missing_blendshapes.emplace_back(FaceInputName(i));
  }
  if (live_link && !missing_blendshapes.empty()) {
    std::string list;
    for (size_t i = 0; i < missing_blendshapes.size() && i < 6; ++i) {
      list += (i ? ", " : "") + PascalCase(missing_blendshapes[i]);
    }
    if (missing_blendshapes.size() > 6) list += ", ...";
    Fail(At(path, header.line, 0) + ": header lacks " + std::to_string(missing_blendshapes.size()) +
         " of the 52 blendshapes: " + list);
  }
  const int frames = static_cast<int>(rows.size()) - 1;
  if (frames <= 0) Fail(path + ":" + std::to_string(header.line) + ": header only: no frames");
  track.values = Eigen::MatrixXd::Zero(frames, kNumFaceInputs);
  track.eye_angles_rad = Eigen::MatrixXd::Zero(has_eyes ? frames : 0, 6);
  track.times_s.reserve(static_cast<size_t>(frames));
  double timecode_fps = options.timecode_fps;
  if (live_link && timecode_fps == kDetectTimecodeFps) {
    // The largest frame field bounds the rate; a malformed cell is reported below.
    double max_frame = 0.0;
    for (int f = 0; f < frames; ++f) {
      const CsvRow& row = rows[static_cast<size_t>(f) + 1];
      double absolute = 0.0;
      if (row.cells.empty() ||
          !ParseTimecode(row.cells[0], std::numeric_limits<double>::infinity(), &absolute)) {
        continue;
      }
      const std::string_view cell = row.cells[0];
      double frame = 0.0;
      if (ParseNumber(cell.substr(cell.rfind(':') + 1), &frame)) {
        max_frame = std::max(max_frame, frame);
      }
    }
    timecode_fps = 60.0;
    for (const double fps : {24.0, 25.0, 30.0, 48.0, 50.0, 60.0}) {
      if (max_frame < fps) {
        timecode_fps = fps;
        break;
      }
    }
  }
  if (live_link) track.timecode_fps = timecode_fps;
  std::optional<double> first_time;
  for (int f = 0; f < frames; ++f) {
    const CsvRow& row = rows[static_cast<size_t>(f) + 1];
    if (row.cells.size() != header.cells.size()) {
      Fail(path + ":" + std::to_string(row.line) + ": expected " +
           std::to_string(header.cells.size()) + " cells like the header, found " +
           std::to_string(row.cells.size()));
    }
    double time = 0.0;
    if (live_link) {
      double absolute = 0.0;
      if (!ParseTimecode(row.cells[0], timecode_fps, &absolute)) {
        Fail(At(path, row.line, 0) + ": expected a timecode HH:MM:SS:FF.mmm (frames below " +
             FormatDouble(timecode_fps) + " fps), found " + Quoted(row.cells[0]));
      }
      if (!first_time) first_time = absolute;
      time = absolute - *first_time;
      double count = 0.0;
      if (!ParseNumber(row.cells[1], &count) || count < 0 || count != std::floor(count)) {
        Fail(At(path, row.line, 1) + ": expected a whole BlendShapeCount, found " +
             Quoted(row.cells[1]));
      }
    } else if (!ParseNumber(row.cells[0], &time)) {
      Fail(At(path, row.line, 0) + ": expected a time in seconds, found " + Quoted(row.cells[0]));
    }
    if (!track.times_s.empty() && !(time > track.times_s.back())) {
      Fail(At(path, row.line, 0) + ": time must increase: " + FormatDouble(time) + " s after " +
           FormatDouble(track.times_s.back()) + " s");
    }
    track.times_s.push_back(time);
    for (size_t c = first_data_column; c < row.cells.size(); ++c) {
      const Column& column = columns[c];
      double value = 0.0;
      if (!ParseNumber(row.cells[c], &value)) {
        Fail(At(path, row.line, c) + ": column " + Quoted(header.cells[c]) +
             ": expected a finite number, found " + Quoted(row.cells[c]));
      }
      if (column.kind == Column::Kind::kIgnored) continue;
      if (column.kind == Column::Kind::kEye) {
        if (std::abs(value) > kPi) {
          Fail(At(path, row.line, c) + ": column " + Quoted(header.cells[c]) +
               ": expected an eye angle within ±pi rad, found " + FormatDouble(value));
        }
        track.eye_angles_rad(f, column.index) = value;
        continue;
      }
      const std::string problem =
          StoreValue(column.index, value, options.tolerance, &track.values(f, column.index));
      if (!problem.empty()) {
        Fail(At(path, row.line, c) + ": column " + Quoted(header.cells[c]) + ": " + problem);
      }
    }
  }
  return track;
}

const Json& Require(const Json& root, const char* key, const std::string& path) {
  const auto it = root.find(key);
  if (it == root.end()) Fail(path + ": missing key '" + key + "'");
  return *it;
}

double JsonNumber(const Json& value, const std::string& where) {
  if (!value.is_number()) Fail(where + ": expected a number, found " + Quoted(value.dump()));
  const double number = value.get<double>();
  if (!std::isfinite(number)) Fail(where + ": expected a finite number");
  return number;
}

std::string Indexed(const char* key, size_t i) {
  return std::string(key) + "[" + std::to_string(i) + "]";
}

std::string Indexed(const char* key, size_t i, size_t j) {
  return Indexed(key, i) + "[" + std::to_string(j) + "]";
}

}  // namespace

BlendshapeTrack ReadLiveLinkFaceCsv(const std::string& path, const BlendshapeReadOptions& options) {
  if (!(options.timecode_fps > 0.0) && options.timecode_fps != kDetectTimecodeFps) {
    throw std::invalid_argument("timecode fps must be > 0 (or kDetectTimecodeFps)");
  }
  return ReadCsv(path, options, true);
}

BlendshapeTrack ReadBlendshapeCsv(const std::string& path, const BlendshapeReadOptions& options) {
  return ReadCsv(path, options, false);
}

BlendshapeTrack ReadBlendshapeJson(const std::string& path, const BlendshapeReadOptions& options) {
  const std::string text = ReadWholeFile(path);
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::parse_error& e) {
    Fail(path + ": not valid JSON (byte " + std::to_string(e.byte) + ")");
  }
  if (!root.is_object()) Fail(path + ": expected a JSON object at the top level");
  for (const auto& item : root.items()) {
    static const std::array<std::string_view, 6> kKeys = {"times", "fps",     "names",
                                                          "order", "weights", "head"};
    if (std::find(kKeys.begin(), kKeys.end(), item.key()) == kKeys.end()) {
      Fail(path + ": unknown key '" + item.key() +
           "' (expected times or fps, names or order, weights, head)");
    }
  }
  const Json& weights = Require(root, "weights", path);
  if (!weights.is_array() || weights.empty()) {
    Fail(path + ": weights: expected a non-empty array of frames");
  }
  // Which face input each position of a row holds (-1: ignored, MediaPipe's _neutral).
  std::vector<int> inputs;
  std::vector<std::string> names;
  if (root.contains("names")) {
    if (root.contains("order")) Fail(path + ": give either 'names' or 'order', not both");
    const Json& list = root["names"];
    if (!list.is_array()) Fail(path + ": names: expected an array of strings");
    std::vector<bool> seen(kNumFaceInputs, false);
    for (size_t i = 0; i < list.size(); ++i) {
      if (!list[i].is_string()) Fail(path + ": " + Indexed("names", i) + ": expected a string");
      const std::string name = list[i].get<std::string>();
      const int input = FindFaceInput(name);
      if (input < 0 && !EqualsIgnoringCase(name, "_neutral")) {
        Fail(path + ": " + Indexed("names", i) + ": unknown blendshape " + Quoted(name));
      }
      if (input >= 0) {
        if (seen[static_cast<size_t>(input)]) {
          Fail(path + ": " + Indexed("names", i) + ": duplicate name " + Quoted(name));
        }
        seen[static_cast<size_t>(input)] = true;
      }
      inputs.push_back(input);
      names.push_back(name);
    }
  } else {
    BlendshapeOrder order = options.order;
    if (root.contains("order")) {
      if (!root["order"].is_string()) Fail(path + ": order: expected a string");
      try {
        order = ParseBlendshapeOrder(root["order"].get<std::string>());
      } catch (const std::invalid_argument& e) {
        Fail(path + ": order: " + e.what());
      }
    }
    inputs = BlendshapeOrderIndices(order);
    names = BlendshapeOrderNames(order);
  }
  const size_t frames = weights.size();
  BlendshapeTrack track;
  track.source = path;
  track.values = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(frames), kNumFaceInputs);
  std::vector<bool> given(kNumFaceInputs, false);
  for (int input : inputs) {
    if (input >= 0) given[static_cast<size_t>(input)] = true;
  }
  for (size_t f = 0; f < frames; ++f) {
    const Json& row = weights[f];
    if (!row.is_array() || row.size() != inputs.size()) {
      Fail(path + ": " + Indexed("weights", f) + ": expected an array of " +
           std::to_string(inputs.size()) + " numbers, found " +
           (row.is_array() ? std::to_string(row.size()) + " values" : Quoted(row.dump())));
    }
    for (size_t i = 0; i < inputs.size(); ++i) {
      const std::string where = path + ": " + Indexed("weights", f, i) + " (" + names[i] + ")";
      const double value = JsonNumber(row[i], where);
      if (inputs[i] < 0) continue;
      const std::string problem =
          StoreValue(inputs[i], value, options.tolerance,
                     &track.values(static_cast<Eigen::Index>(f), inputs[i]));
      if (!problem.empty()) Fail(where + ": " + problem);
    }
  }
  if (root.contains("head")) {
    const Json& head = root["head"];
    if (!head.is_array() || head.size() != frames) {
      Fail(path + ": head: expected one [yaw, pitch, roll] per frame (" + std::to_string(frames) +
           ")");
    }
    for (size_t f = 0; f < frames; ++f) {
      if (!head[f].is_array() || head[f].size() != 3) {
        Fail(path + ": " + Indexed("head", f) + ": expected [yaw, pitch, roll] in rad");
      }
      for (size_t a = 0; a < 3; ++a) {
        const std::string where = path + ": " + Indexed("head", f, a);
        const int input = kNumBlendshapes + static_cast<int>(a);
        const std::string problem =
            StoreValue(input, JsonNumber(head[f][a], where), options.tolerance,
                       &track.values(static_cast<Eigen::Index>(f), input));
        if (!problem.empty()) Fail(where + ": " + problem);
        given[static_cast<size_t>(input)] = true;
      }
    }
  }
  for (int i = 0; i < kNumFaceInputs; ++i) {
    if (!given[static_cast<size_t>(i)]) track.missing.emplace_back(FaceInputName(i));
  }
  const bool has_times = root.contains("times");
  if (has_times == root.contains("fps")) Fail(path + ": expected exactly one of 'times' or 'fps'");
  if (has_times) {
    const Json& times = root["times"];
    if (!times.is_array() || times.size() != frames) {
      Fail(path + ": times: expected one time per frame (" + std::to_string(frames) + ")");
    }
    for (size_t f = 0; f < frames; ++f) {
      const double t = JsonNumber(times[f], path + ": " + Indexed("times", f));
      if (f > 0 && !(t > track.times_s.back())) {
        Fail(path + ": " + Indexed("times", f) + ": time must increase: " + FormatDouble(t) +
             " s after " + FormatDouble(track.times_s.back()) + " s");
      }
      track.times_s.push_back(t);
    }
  } else {
    const double fps = JsonNumber(root["fps"], path + ": fps");
    if (!(fps > 0.0)) Fail(path + ": fps: expected a rate > 0, found " + FormatDouble(fps));
    for (size_t f = 0; f < frames; ++f) track.times_s.push_back(static_cast<double>(f) / fps);
  }
  return track;
}

BlendshapeTrack ReadBlendshapes(const std::string& path, const BlendshapeReadOptions& options) {
  const std::string extension = std::filesystem::path(path).extension().string();
  if (EqualsIgnoringCase(extension, ".json")) return ReadBlendshapeJson(path, options);
  if (!EqualsIgnoringCase(extension, ".csv")) {
    Fail(path + ": unknown extension '" + extension + "' (expected .csv or .json)");
  }
  const std::string text = ReadWholeFile(path);
  const std::vector<CsvRow> rows = SplitCsv(text);
  if (!rows.empty() && EqualsIgnoringCase(rows.front().cells.front(), "Timecode")) {
    return ReadLiveLinkFaceCsv(path, options);
  }
  return ReadBlendshapeCsv(path, options);
}

BlendshapeTrack ResampleBlendshapeTrack(const BlendshapeTrack& track, double hz) {
  if (!(hz > 0.0)) throw std::invalid_argument("ResampleBlendshapeTrack: hz must be > 0");
  if (track.times_s.empty()) throw std::invalid_argument("ResampleBlendshapeTrack: empty track");
  BlendshapeTrack out;
  out.missing = track.missing;
  out.source = track.source;
  out.timecode_fps = track.timecode_fps;
  const double start = track.times_s.front();
  const double span = track.times_s.back() - start;
  const int frames = static_cast<int>(std::floor(span * hz + 1e-9)) + 1;
  const bool eyes = track.eye_angles_rad.rows() > 0;
  out.values.resize(frames, track.values.cols());
  out.eye_angles_rad.resize(eyes ? frames : 0, track.eye_angles_rad.cols());
  size_t i = 0;
  for (int f = 0; f < frames; ++f) {
    const double t = start + f / hz;
    out.times_s.push_back(t);
    while (i + 1 < track.times_s.size() && track.times_s[i + 1] <= t) ++i;
    const size_t j = std::min(i + 1, track.times_s.size() - 1);
    const double dt = track.times_s[j] - track.times_s[i];
    const double a = dt > 0.0 ? std::clamp((t - track.times_s[i]) / dt, 0.0, 1.0) : 0.0;
    const auto ri = static_cast<Eigen::Index>(i);
    const auto rj = static_cast<Eigen::Index>(j);
    out.values.row(f) = (1.0 - a) * track.values.row(ri) + a * track.values.row(rj);
    if (eyes) {
      out.eye_angles_rad.row(f) =
          (1.0 - a) * track.eye_angles_rad.row(ri) + a * track.eye_angles_rad.row(rj);
    }
  }
  return out;
}

void WriteLiveLinkFaceCsv(const BlendshapeTrack& track, const std::string& path, double fps) {
  if (!(fps > 0.0)) throw std::invalid_argument("Live Link Face fps must be > 0");
  std::string out = "Timecode,BlendShapeCount";
  for (std::string_view name : kArkitNames) out += "," + PascalCase(name);
  out += ",HeadYaw,HeadPitch,HeadRoll";
  for (std::string_view name : kEyeAngleNames) out += "," + std::string(name);
  out += "\n";
  const double start = track.times_s.empty() ? 0.0 : track.times_s.front();
  for (int f = 0; f < track.num_frames(); ++f) {
    // Whole milliseconds of frames keep the written timecodes readable and increasing.
    const double frames_total =
        std::round((track.times_s[static_cast<size_t>(f)] - start) * fps * 1000.0) / 1000.0;
    const double whole_seconds = std::floor(frames_total / fps + 1e-9);
    const double frame_in_second = frames_total - whole_seconds * fps;
    const long long s = static_cast<long long>(whole_seconds);
    char timecode[64];
    std::snprintf(timecode, sizeof(timecode), "%02lld:%02lld:%02lld:%06.3f", s / 3600 % 24,
                  s / 60 % 60, s % 60, std::max(0.0, frame_in_second));
    out += timecode;
    out += ",61";
    for (int i = 0; i < kNumFaceInputs; ++i) out += "," + FormatDouble(track.values(f, i));
    for (int e = 0; e < 6; ++e) {
      out += "," + FormatDouble(track.eye_angles_rad.rows() > f ? track.eye_angles_rad(f, e) : 0.0);
    }
    out += "\n";
  }
  WriteFileAtomically(path, out);
}

void WriteBlendshapeCsv(const BlendshapeTrack& track, const std::string& path,
                        BlendshapeOrder order) {
  const std::vector<std::string>& names = BlendshapeOrderNames(order);
  const std::vector<int>& indices = BlendshapeOrderIndices(order);
  std::string out = "time";
  for (const std::string& name : names) out += "," + name;
  for (std::string_view name : kHeadAngleNames) out += "," + std::string(name);
  out += "\n";
  for (int f = 0; f < track.num_frames(); ++f) {
    out += FormatDouble(track.times_s[static_cast<size_t>(f)]);
    for (int index : indices) out += "," + FormatDouble(index < 0 ? 0.0 : track.values(f, index));
    for (int a = 0; a < kNumHeadAngles; ++a) {
      out += "," + FormatDouble(track.values(f, kNumBlendshapes + a));
    }
    out += "\n";
  }
  WriteFileAtomically(path, out);
}

void WriteBlendshapeJson(const BlendshapeTrack& track, const std::string& path,
                         BlendshapeOrder order) {
  const std::vector<int>& indices = BlendshapeOrderIndices(order);
  Json root;
  root["times"] = track.times_s;
  root["names"] = BlendshapeOrderNames(order);
  Json weights = Json::array();
  Json head = Json::array();
  for (int f = 0; f < track.num_frames(); ++f) {
    Json row = Json::array();
    for (int index : indices) row.push_back(index < 0 ? 0.0 : track.values(f, index));
    weights.push_back(std::move(row));
    head.push_back({track.values(f, kNumBlendshapes), track.values(f, kNumBlendshapes + 1),
                    track.values(f, kNumBlendshapes + 2)});
  }
  root["weights"] = std::move(weights);
  root["head"] = std::move(head);
  WriteFileAtomically(path, root.dump(1) + "\n");
}

}  // namespace rehearse::core
