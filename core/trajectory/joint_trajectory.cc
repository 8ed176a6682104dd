#include "core/trajectory/joint_trajectory.h"

#include "core/common/atomic_file.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <utility>

#include <nlohmann/json.hpp>

namespace rehearse::core {
namespace {

using Json = nlohmann::json;

/// Base columns in the order of a BasePose: position (m), then quaternion w, x, y, z.
constexpr std::array<std::string_view, 7> kBaseColumns = {"base_x",  "base_y",  "base_z", "base_qw",
                                                          "base_qx", "base_qy", "base_qz"};
constexpr size_t kBaseQw = 3;
/// A base quaternion shorter than this carries no rotation: refused rather than normalised.
constexpr double kMinQuaternionNorm = 1e-6;
/// A quaternion this close to unit length is kept as is, so written files read back exactly.
constexpr double kUnitSquaredNormTolerance = 1e-12;
/// Longest file text quoted in a message.
constexpr size_t kMaxQuotedChars = 40;

[[noreturn]] void Fail(const std::string& message) { throw std::runtime_error(message); }

std::string Truncated(std::string_view text) {
  if (text.size() <= kMaxQuotedChars) return std::string(text);
  return std::string(text.substr(0, kMaxQuotedChars)) + "...";
}

/// 'text', shortened when long: how messages show what the file contained.
std::string Quoted(std::string_view text) { return "'" + Truncated(text) + "'"; }

/// Shortest text that reads back to the same double.
void AppendDouble(double value, std::string* out) {
  std::array<char, 32> buffer;
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  out->append(buffer.data(), result.ptr);
}

std::string FormatDouble(double value) {
  std::string text;
  AppendDouble(value, &text);
  return text;
}

std::string_view Trim(std::string_view text) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t'; };
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

std::string Join(const std::vector<std::string>& items, std::string_view separator) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += separator;
    out += items[i];
  }
  return out;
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
  // A directory opens fine on Linux and fails here with EISDIR.
  if (std::ferror(file.get()) != 0) Fail(path + ": cannot read: " + std::strerror(errno));
  return text;
}

enum class NumberStatus { kOk, kNotANumber, kNotFinite, kOutOfRange };

/// Parses the whole cell as a double, independent of the locale. A leading '+' is accepted
/// (std::from_chars refuses it, spreadsheets write it).
NumberStatus ParseNumber(std::string_view cell, double* value) {
  std::string_view digits = cell;
  if (digits.size() > 1 && digits.front() == '+' && digits[1] != '-') digits.remove_prefix(1);
  if (digits.empty()) return NumberStatus::kNotANumber;
  const char* end = digits.data() + digits.size();
  const auto [ptr, error] = std::from_chars(digits.data(), end, *value);
  if (ptr != end) return NumberStatus::kNotANumber;
  if (error == std::errc::result_out_of_range) return NumberStatus::kOutOfRange;
  if (error != std::errc()) return NumberStatus::kNotANumber;
  if (!std::isfinite(*value)) return NumberStatus::kNotFinite;
  return NumberStatus::kOk;
}

const char* NumberProblem(NumberStatus status) {
  switch (status) {
    case NumberStatus::kOk:
      break;
    case NumberStatus::kNotANumber:
      return "expected a number";
    case NumberStatus::kNotFinite:
      return "expected a finite number";
    case NumberStatus::kOutOfRange:
      return "expected a number within the range of a double";
  }
  return "";
}

/// Why `name` cannot be a joint column (it would not survive a CSV round trip), or nullptr.
const char* JointNameProblem(std::string_view name) {
  if (name.empty()) return "expected a joint name";
  if (name == "time") return "expected a joint name, not the reserved 'time'";
  if (std::find(kBaseColumns.begin(), kBaseColumns.end(), name) != kBaseColumns.end()) {
    return "expected a joint name, not a reserved base column";
  }
  if (name.find_first_of(",\r\n") != std::string_view::npos) {
    return "expected a joint name without commas or line breaks";
  }
  if (Trim(name) != name) return "expected a joint name without surrounding spaces";
  return nullptr;
}

/// Unit quaternion from w, x, y, z; false when the norm is too small to carry a rotation.
bool MakeOrientation(double w, double x, double y, double z, Eigen::Quaterniond* orientation) {
  *orientation = Eigen::Quaterniond(w, x, y, z);
  const double squared_norm = orientation->squaredNorm();
  if (!(std::sqrt(squared_norm) >= kMinQuaternionNorm)) return false;
  if (std::abs(squared_norm - 1.0) > kUnitSquaredNormTolerance) orientation->normalize();
  return true;
}

// ---------------------------------------------------------------------------------------------
// CSV

struct CsvLine {
  int number = 0;
  std::string_view text;
};

std::vector<std::string_view> SplitCells(std::string_view line) {
  std::vector<std::string_view> cells;
  while (true) {
    const size_t comma = line.find(',');
    cells.push_back(Trim(line.substr(0, comma)));
    if (comma == std::string_view::npos) break;
    line.remove_prefix(comma + 1);
  }
  return cells;
}

}  // namespace

Eigen::Isometry3d BasePose::ToIsometry() const {
  Eigen::Isometry3d X_world_base = Eigen::Isometry3d::Identity();
  X_world_base.linear() = orientation.normalized().toRotationMatrix();
  X_world_base.translation() = position_m;
  return X_world_base;
}

double JointTrajectory::duration_s() const {
  return times_s.empty() ? 0.0 : times_s.back() - times_s.front();
}

JointTrajectory ReadTrajectoryCsv(const std::string& path) {
  const std::string text = ReadWholeFile(path);
  std::string_view rest = text;
  if (rest.starts_with("\xEF\xBB\xBF")) rest.remove_prefix(3);

  // Content lines with their 1-based numbers; comments and blank lines are skipped here.
  std::vector<CsvLine> lines;
  int line_count = 0;
  while (!rest.empty()) {
    ++line_count;
    const size_t newline = rest.find('\n');
    std::string_view line = rest.substr(0, newline);
    rest = newline == std::string_view::npos ? std::string_view() : rest.substr(newline + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string_view trimmed = Trim(line);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    lines.push_back({line_count, line});
  }
  const auto at = [&path](int line, size_t column) {
    return path + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
  };
  if (lines.empty()) {
    Fail(at(1, 1) + "expected a header line 'time,<joint>,...', found " +
         (text.empty() ? "an empty file" : "only comments and blank lines"));
  }

  // Header: time, then joints and the base columns in any order.
  const CsvLine& header = lines.front();
  const std::vector<std::string_view> names = SplitCells(header.text);
  if (names[0] != "time") {
    Fail(at(header.number, 1) + "expected the first column to be 'time', found " +
         Quoted(names[0]));
  }
  std::unordered_map<std::string_view, size_t> column_of_name;
  std::array<size_t, kBaseColumns.size()> base_cells{};
  std::vector<std::string> base_present;
  std::vector<size_t> joint_cells;
  for (size_t c = 0; c < names.size(); ++c) {
    if (names[c].empty()) Fail(at(header.number, c + 1) + "expected a column name, found ''");
    const auto [it, inserted] = column_of_name.emplace(names[c], c + 1);
    if (!inserted) {
      Fail(at(header.number, c + 1) + "expected each column once, found " + Quoted(names[c]) +
           " again (first at column " + std::to_string(it->second) + ")");
    }
    if (c == 0) continue;
    const auto base = std::find(kBaseColumns.begin(), kBaseColumns.end(), names[c]);
    if (base == kBaseColumns.end()) {
      joint_cells.push_back(c);
    } else {
      base_cells[static_cast<size_t>(base - kBaseColumns.begin())] = c;
      base_present.push_back(Quoted(names[c]));
    }
  }
  const bool has_base = !base_present.empty();
  if (has_base && base_present.size() != kBaseColumns.size()) {
    std::vector<std::string> missing;
    size_t first_cell = names.size();
    for (size_t b = 0; b < kBaseColumns.size(); ++b) {
      if (base_cells[b] == 0) {
        missing.emplace_back(kBaseColumns[b]);
      } else {
        first_cell = std::min(first_cell, base_cells[b]);
      }
    }
    Fail(at(header.number, first_cell + 1) +
         "expected all 7 base columns (base_x, base_y, base_z, base_qw, base_qx, base_qy, "
         "base_qz) or none, found only " +
         Join(base_present, ", ") + " (missing " + Join(missing, ", ") + ")");
  }
  if (lines.size() == 1) {
    Fail(at(line_count + 1, 1) +
         "expected at least one frame after the header, found the end of the file");
  }

  JointTrajectory trajectory;
  trajectory.source = path;
  const auto num_frames = static_cast<Eigen::Index>(lines.size() - 1);
  const auto num_joints = static_cast<Eigen::Index>(joint_cells.size());
  for (size_t cell : joint_cells) {
    trajectory.joint_names.emplace_back(names[cell]);
    trajectory.joint_locations.push_back(path + ":" + std::to_string(header.number) + ":" +
                                         std::to_string(cell + 1));
  }
  trajectory.times_s.reserve(static_cast<size_t>(num_frames));
  trajectory.positions.resize(num_frames, num_joints);
  if (has_base) trajectory.base_poses.emplace().reserve(static_cast<size_t>(num_frames));

  std::vector<double> values(names.size());
  for (Eigen::Index f = 0; f < num_frames; ++f) {
    const CsvLine& line = lines[static_cast<size_t>(f) + 1];
    const std::vector<std::string_view> cells = SplitCells(line.text);
    if (cells.size() != names.size()) {
      Fail(at(line.number, std::min(cells.size(), names.size()) + 1) + "expected " +
           std::to_string(names.size()) + " cells (one per header column), found " +
           std::to_string(cells.size()));
    }
    for (size_t c = 0; c < cells.size(); ++c) {
      const NumberStatus status = ParseNumber(cells[c], &values[c]);
      if (status != NumberStatus::kOk) {
        Fail(at(line.number, c + 1) + "column " + Quoted(names[c]) + ": " + NumberProblem(status) +
             ", found " + Quoted(cells[c]));
      }
    }
    if (f > 0 && !(values[0] > trajectory.times_s.back())) {
      Fail(at(line.number, 1) + "column 'time': expected a time after " +
           FormatDouble(trajectory.times_s.back()) + " s (line " +
           std::to_string(lines[static_cast<size_t>(f)].number) + "), found " + Quoted(cells[0]));
    }
    trajectory.times_s.push_back(values[0]);
    for (Eigen::Index j = 0; j < num_joints; ++j) {
      trajectory.positions(f, j) = values[joint_cells[static_cast<size_t>(j)]];
    }
    if (has_base) {
      const auto base = [&](size_t b) { return values[base_cells[b]]; };
      BasePose pose;
      pose.position_m = Eigen::Vector3d(base(0), base(1), base(2));
      if (!MakeOrientation(base(3), base(4), base(5), base(6), &pose.orientation)) {
        std::string found;
        for (size_t b = kBaseQw; b < kBaseColumns.size(); ++b) {
          if (b > kBaseQw) found += ", ";
          found += cells[base_cells[b]];
        }
        Fail(at(line.number, base_cells[kBaseQw] + 1) +
             "base quaternion (base_qw, base_qx, base_qy, base_qz): expected a non-zero "
             "quaternion, found " +
             Quoted(found));
      }
      trajectory.base_poses->push_back(pose);
    }
  }
  return trajectory;
}

// ---------------------------------------------------------------------------------------------
// JSON

namespace {

/// A JSON value as a message shows it: `"abc"`, `null`, `[1,2]` (shortened when long).
std::string FoundJson(const Json& value) {
  return Truncated(value.dump(-1, ' ', false, Json::error_handler_t::replace));
}

std::string Indexed(std::string_view key, size_t i) {
  return std::string(key) + "[" + std::to_string(i) + "]";
}

std::string Indexed(std::string_view key, size_t i, size_t j) {
  return Indexed(key, i) + "[" + std::to_string(j) + "]";
}

class JsonReader {
 public:
  explicit JsonReader(const std::string& path) : path_(path) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& message) const {
    rehearse::core::Fail(path_ + ": " + key + ": " + message);
  }

  const Json& Array(const Json& document, const char* key) const {
    const auto it = document.find(key);
    if (it == document.end()) {
      rehearse::core::Fail(path_ + ": expected a key \"" + key + "\", found none");
    }
    if (!it->is_array()) Fail(key, "expected an array, found " + FoundJson(*it));
    return *it;
  }

  /// `make_key` builds the key path only when there is something to report.
  template <typename MakeKey>
  double Number(const Json& value, MakeKey make_key) const {
    if (!value.is_number()) Fail(make_key(), "expected a number, found " + FoundJson(value));
    const double number = value.get<double>();
    if (!std::isfinite(number))
      Fail(make_key(), "expected a finite number, found " + FoundJson(value));
    return number;
  }

  template <typename MakeKey>
  const Json& Row(const Json& value, size_t size, const char* what, MakeKey make_key) const {
    if (!value.is_array()) {
      Fail(make_key(), "expected an array of " + std::to_string(size) + " numbers " + what +
                           ", found " + FoundJson(value));
    }
    if (value.size() != size) {
      Fail(make_key(), "expected " + std::to_string(size) + " numbers " + what + ", found " +
                           std::to_string(value.size()));
    }
    return value;
  }

 private:
  const std::string& path_;
};

}  // namespace

JointTrajectory ReadTrajectoryJson(const std::string& path) {
  const std::string text = ReadWholeFile(path);
  Json document;
  // what() is "[json.exception.parse_error.101] parse error at line L, column C: ...".
  const auto detail = [](const Json::exception& error) {
    std::string_view what = error.what();
    if (const size_t bracket = what.find("] "); bracket != std::string_view::npos) {
      what.remove_prefix(bracket + 2);
    }
    return std::string(what);
  };
  try {
    document = Json::parse(text);
  } catch (const Json::parse_error& error) {
    Fail(path + ": byte " + std::to_string(error.byte) + ": invalid JSON: " + detail(error));
  } catch (const Json::exception& error) {
    // A number too large for a double ("number overflow parsing '1e999'") has no byte offset.
    Fail(path + ": invalid JSON: " + detail(error));
  }
  const JsonReader reader(path);
  if (!document.is_object()) {
    Fail(path + ": expected an object {\"times\", \"joints\", \"positions\"[, \"base\"]}, found " +
         FoundJson(document));
  }
  for (const auto& item : document.items()) {
    const std::string& key = item.key();
    if (key != "times" && key != "joints" && key != "positions" && key != "base") {
      Fail(path +
           ": expected only the keys \"times\", \"joints\", \"positions\" and \"base\", "
           "found \"" +
           Truncated(key) + "\"");
    }
  }

  JointTrajectory trajectory;
  trajectory.source = path;

  const Json& times = reader.Array(document, "times");
  if (times.empty()) reader.Fail("times", "expected at least one frame, found []");
  for (size_t f = 0; f < times.size(); ++f) {
    const double time = reader.Number(times[f], [f] { return Indexed("times", f); });
    if (f > 0 && !(time > trajectory.times_s.back())) {
      reader.Fail(Indexed("times", f),
                  "expected a time after " + FormatDouble(trajectory.times_s.back()) + " s (" +
                      Indexed("times", f - 1) + "), found " + FoundJson(times[f]));
    }
    trajectory.times_s.push_back(time);
  }

  const Json& joints = reader.Array(document, "joints");
  std::unordered_map<std::string, size_t> index_of_name;
  for (size_t j = 0; j < joints.size(); ++j) {
    const std::string key = Indexed("joints", j);
    if (!joints[j].is_string()) {
      reader.Fail(key, "expected a joint name, found " + FoundJson(joints[j]));
    }
    const std::string& name = joints[j].get_ref<const std::string&>();
    if (const char* problem = JointNameProblem(name)) {
      reader.Fail(key, std::string(problem) + ", found " + FoundJson(joints[j]));
    }
    const auto [it, inserted] = index_of_name.emplace(name, j);
    if (!inserted) {
      reader.Fail(key, "expected each joint once, found " + FoundJson(joints[j]) +
                           " again (first at " + Indexed("joints", it->second) + ")");
    }
    trajectory.joint_names.push_back(name);
    trajectory.joint_locations.push_back(path + ": " + key);
  }

  const size_t num_frames = times.size();
  const size_t num_joints = joints.size();
  const Json& positions = reader.Array(document, "positions");
  if (positions.size() != num_frames) {
    reader.Fail("positions", "expected " + std::to_string(num_frames) +
                                 " rows (one per time), found " + std::to_string(positions.size()));
  }
  trajectory.positions.resize(static_cast<Eigen::Index>(num_frames),
                              static_cast<Eigen::Index>(num_joints));
  for (size_t f = 0; f < num_frames; ++f) {
    const Json& row = reader.Row(positions[f], num_joints, "(one per joint)",
                                 [f] { return Indexed("positions", f); });
    for (size_t j = 0; j < num_joints; ++j) {
      trajectory.positions(static_cast<Eigen::Index>(f), static_cast<Eigen::Index>(j)) =
          reader.Number(row[j], [f, j] { return Indexed("positions", f, j); });
    }
  }

  if (document.contains("base")) {
    const Json& base = reader.Array(document, "base");
    if (base.size() != num_frames) {
      reader.Fail("base", "expected " + std::to_string(num_frames) +
                              " poses (one per time), found " + std::to_string(base.size()));
    }
    std::vector<BasePose>& poses = trajectory.base_poses.emplace();
    poses.reserve(num_frames);
    for (size_t f = 0; f < num_frames; ++f) {
      const Json& row = reader.Row(base[f], kBaseColumns.size(), "[x, y, z, qw, qx, qy, qz]",
                                   [f] { return Indexed("base", f); });
      std::array<double, kBaseColumns.size()> v{};
      for (size_t b = 0; b < v.size(); ++b) {
        v[b] = reader.Number(row[b], [f, b] { return Indexed("base", f, b); });
      }
      BasePose pose;
      pose.position_m = Eigen::Vector3d(v[0], v[1], v[2]);
      if (!MakeOrientation(v[3], v[4], v[5], v[6], &pose.orientation)) {
        reader.Fail(Indexed("base", f),
                    "expected a non-zero quaternion (qw, qx, qy, qz), found " + FoundJson(row));
      }
      poses.push_back(pose);
    }
  }
  return trajectory;
}

JointTrajectory ReadTrajectory(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".csv") return ReadTrajectoryCsv(path);
  if (extension == ".json") return ReadTrajectoryJson(path);
  Fail(path + ": expected a motion file ending in .csv or .json, found " +
       (extension.empty() ? std::string("no extension") : Quoted(extension)));
}

// ---------------------------------------------------------------------------------------------
// Writing

namespace {

/// Throws std::invalid_argument unless the sizes of `trajectory` agree with each other.
void RequireConsistentShape(const JointTrajectory& trajectory, const std::string& context) {
  const auto num_frames = static_cast<Eigen::Index>(trajectory.times_s.size());
  const auto num_joints = static_cast<Eigen::Index>(trajectory.joint_names.size());
  std::string problem;
  if (trajectory.positions.rows() != num_frames || trajectory.positions.cols() != num_joints) {
    problem = "positions is " + std::to_string(trajectory.positions.rows()) + "x" +
              std::to_string(trajectory.positions.cols()) + ", expected " +
              std::to_string(num_frames) + " frames x " + std::to_string(num_joints) + " joints";
  } else if (trajectory.base_poses &&
             static_cast<Eigen::Index>(trajectory.base_poses->size()) != num_frames) {
    problem = "base_poses has " + std::to_string(trajectory.base_poses->size()) +
              " poses, expected " + std::to_string(num_frames);
  }
  if (!problem.empty())
    throw std::invalid_argument(context + ": inconsistent trajectory: " + problem);
}

/// Refuses, naming `path`, a trajectory the readers would refuse, so every written file reads
/// back.
void RequireWritable(const JointTrajectory& trajectory, const std::string& path) {
  RequireConsistentShape(trajectory, path);
  const auto fail = [&path](const std::string& what) {
    Fail(path + ": cannot write trajectory: " + what);
  };
  if (trajectory.times_s.empty()) fail("expected at least one frame, found none");
  for (size_t f = 0; f < trajectory.times_s.size(); ++f) {
    const double time = trajectory.times_s[f];
    if (!std::isfinite(time)) fail(Indexed("times_s", f) + " is not finite");
    if (f > 0 && !(time > trajectory.times_s[f - 1])) {
      fail(Indexed("times_s", f) + " = " + FormatDouble(time) + " does not come after " +
           FormatDouble(trajectory.times_s[f - 1]));
    }
  }
  std::unordered_map<std::string_view, size_t> index_of_name;
  for (size_t j = 0; j < trajectory.joint_names.size(); ++j) {
    const std::string& name = trajectory.joint_names[j];
    if (const char* problem = JointNameProblem(name)) {
      fail(Indexed("joint_names", j) + ": " + problem + ", found " + Quoted(name));
    }
    if (!index_of_name.emplace(name, j).second) {
      fail(Indexed("joint_names", j) + ": expected each joint once, found " + Quoted(name) +
           " again");
    }
  }
  if (!trajectory.positions.allFinite()) fail("positions has a NaN or infinite value");
  if (trajectory.base_poses) {
    for (size_t f = 0; f < trajectory.base_poses->size(); ++f) {
      const BasePose& pose = (*trajectory.base_poses)[f];
      if (!pose.position_m.allFinite() || !pose.orientation.coeffs().allFinite()) {
        fail(Indexed("base_poses", f) + " has a NaN or infinite value");
      }
      if (!(pose.orientation.norm() >= kMinQuaternionNorm)) {
        fail(Indexed("base_poses", f) + " has a zero-norm quaternion");
      }
    }
  }
}

void AppendBase(const BasePose& pose, std::string_view separator, std::string* out) {
  const std::array<double, kBaseColumns.size()> values = {
      pose.position_m.x(),  pose.position_m.y(),  pose.position_m.z(), pose.orientation.w(),
      pose.orientation.x(), pose.orientation.y(), pose.orientation.z()};
  for (size_t b = 0; b < values.size(); ++b) {
    if (b > 0) out->append(separator);
    AppendDouble(values[b], out);
  }
}

}  // namespace

void WriteTrajectoryCsv(const JointTrajectory& trajectory, const std::string& path) {
  RequireWritable(trajectory, path);
  std::string out = "time";
  for (const std::string& name : trajectory.joint_names) out += "," + name;
  if (trajectory.base_poses) {
    for (std::string_view column : kBaseColumns) (out += ",") += column;
  }
  out += "\n";
  for (Eigen::Index f = 0; f < trajectory.positions.rows(); ++f) {
    AppendDouble(trajectory.times_s[static_cast<size_t>(f)], &out);
    for (Eigen::Index j = 0; j < trajectory.positions.cols(); ++j) {
      out += ",";
      AppendDouble(trajectory.positions(f, j), &out);
    }
    if (trajectory.base_poses) {
      out += ",";
      AppendBase((*trajectory.base_poses)[static_cast<size_t>(f)], ",", &out);
    }
    out += "\n";
  }
  WriteFileAtomically(path, out);
}

void WriteTrajectoryJson(const JointTrajectory& trajectory, const std::string& path) {
  RequireWritable(trajectory, path);
  // Written by hand, one frame per line, so the numbers use std::to_chars' shortest form.
  std::string out = "{\n  \"times\": [";
  for (size_t f = 0; f < trajectory.times_s.size(); ++f) {
    if (f > 0) out += ", ";
    AppendDouble(trajectory.times_s[f], &out);
  }
  out += "],\n  \"joints\": [";
  for (size_t j = 0; j < trajectory.joint_names.size(); ++j) {
    if (j > 0) out += ", ";
    out += Json(trajectory.joint_names[j]).dump();
  }
  out += "],\n  \"positions\": [";
  for (Eigen::Index f = 0; f < trajectory.positions.rows(); ++f) {
    out += f > 0 ? ",\n    [" : "\n    [";
    for (Eigen::Index j = 0; j < trajectory.positions.cols(); ++j) {
      if (j > 0) out += ", ";
      AppendDouble(trajectory.positions(f, j), &out);
    }
    out += "]";
  }
  out += "\n  ]";
  if (trajectory.base_poses) {
    out += ",\n  \"base\": [";
    for (size_t f = 0; f < trajectory.base_poses->size(); ++f) {
      out += f > 0 ? ",\n    [" : "\n    [";
      AppendBase((*trajectory.base_poses)[f], ", ", &out);
      out += "]";
    }
    out += "\n  ]";
  }
  out += "\n}\n";
  WriteFileAtomically(path, out);
}

// ---------------------------------------------------------------------------------------------
// Binding

BoundTrajectory BindTrajectory(const JointTrajectory& trajectory, const RobotModel& model,
                               const BindOptions& options) {
  const std::string source = trajectory.source.empty() ? "trajectory" : trajectory.source;
  RequireConsistentShape(trajectory, source);
  const size_t num_columns = trajectory.joint_names.size();
  const auto location = [&](size_t column) {
    if (trajectory.joint_locations.size() == num_columns) return trajectory.joint_locations[column];
    return source + ": " + Indexed("joint_names", column);
  };
  const std::string hint = "; --ignore-unknown-joints drops such columns)";

  BoundTrajectory bound;
  bound.times_s = trajectory.times_s;
  bound.base_poses = trajectory.base_poses;
  bound.source = trajectory.source;

  // Column of the trajectory giving each coordinate of q, or -1.
  const int num_positions = model.num_positions();
  std::vector<Eigen::Index> column_of_q(static_cast<size_t>(num_positions), -1);
  std::vector<std::string> refusals;
  for (size_t c = 0; c < num_columns; ++c) {
    const std::string& name = trajectory.joint_names[c];
    const int joint = model.FindJoint(name);
    const bool fixed = joint >= 0 && model.joint(joint).type == JointType::kFixed;
    if (joint < 0 || fixed) {
      if (options.ignore_unknown_joints) {
        bound.ignored_joints.push_back(name);
      } else if (refusals.empty()) {
        refusals.push_back(location(c) + ": " +
                           (fixed ? "joint " + Quoted(name) + " is a fixed joint (robot " +
                                        Quoted(model.name()) + " cannot move it"
                                  : "unknown joint " + Quoted(name) + " (robot " +
                                        Quoted(model.name()) + " has no such joint") +
                           hint);
      } else {
        refusals.push_back(Quoted(name));
      }
      continue;
    }
    Eigen::Index& column = column_of_q[static_cast<size_t>(model.joint(joint).q_index)];
    if (column >= 0) {
      Fail(location(c) + ": expected each joint once, found " + Quoted(name) + " again (first at " +
           location(static_cast<size_t>(column)) + ")");
    }
    column = static_cast<Eigen::Index>(c);
  }
  if (!refusals.empty()) {
    std::string message = refusals.front();
    if (refusals.size() > 1) {
      message += " (and " + std::to_string(refusals.size() - 1) + " more: " +
                 Join(std::vector<std::string>(refusals.begin() + 1, refusals.end()), ", ") + ")";
    }
    Fail(message);
  }

  std::vector<Eigen::Index> followed_mimics;
  for (int k = 0; k < num_positions; ++k) {
    if (column_of_q[static_cast<size_t>(k)] >= 0) continue;
    const Joint& joint = model.joint(model.joint_of_q(k));
    if (joint.mimic) {
      followed_mimics.push_back(k);
    } else {
      bound.missing_joints.push_back(joint.name);
    }
  }
  if (options.require_all_joints && !bound.missing_joints.empty()) {
    Fail(source + ": missing joints: " + Join(bound.missing_joints, ", ") +
         " (--require-all-joints asks the motion to give every joint of robot " +
         Quoted(model.name()) + ")");
  }

  const Eigen::VectorXd defaults = model.default_positions();
  bound.q.resize(static_cast<Eigen::Index>(trajectory.times_s.size()), num_positions);
  Eigen::VectorXd q(num_positions);
  Eigen::VectorXd enforced(num_positions);
  for (Eigen::Index f = 0; f < bound.q.rows(); ++f) {
    q = defaults;
    for (Eigen::Index k = 0; k < num_positions; ++k) {
      const Eigen::Index column = column_of_q[static_cast<size_t>(k)];
      if (column >= 0) q[k] = trajectory.positions(f, column);
    }
    if (!followed_mimics.empty()) {
      // Only the mimic coordinates the file left out follow their source; given ones stay.
      enforced = q;
      model.EnforceMimic(&enforced);
      for (Eigen::Index k : followed_mimics) q[k] = enforced[k];
    }
    bound.q.row(f) = q.transpose();
  }
  return bound;
}

}  // namespace rehearse::core
