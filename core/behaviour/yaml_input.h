#pragma once

#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

namespace rehearse::core {

/// Where a YAML value was found: the file and the dotted key path ("turns[2].motion.clip"),
/// so every message about it can say "FILE:LINE: key 'PATH': ...". Used by the clip and
/// scenario readers; yaml-cpp stays out of the public headers.
struct YamlAt {
  std::string file;
  std::string key;

  /// The path of a child key ("a.b") or list item ("a[3]").
  YamlAt Child(const std::string& name) const;
  YamlAt Item(size_t index) const;
};

/// Loads a YAML file; throws std::runtime_error "FILE: cannot open WHAT" or "FILE:LINE: ...".
YAML::Node LoadYamlFile(const std::string& path, const std::string& what);

/// Throws std::runtime_error "FILE:LINE: key 'KEY': MESSAGE" with the line of `node`.
[[noreturn]] void YamlFail(const YamlAt& at, const YAML::Node& node, const std::string& message);

/// "'text'", "a list", "a map" or "nothing", for "expected ..., found ..." messages.
std::string YamlFound(const YAML::Node& node);

/// Refuses a node that is not a map, and any key of it not in `allowed` (the message lists the
/// allowed keys).
void YamlCheckMap(const YamlAt& at, const YAML::Node& node, const std::set<std::string>& allowed);

/// The typed value of a scalar node; throws naming the key on a wrong type.
double YamlNumber(const YamlAt& at, const YAML::Node& node);
double YamlPositiveNumber(const YamlAt& at, const YAML::Node& node);
long long YamlInteger(const YamlAt& at, const YAML::Node& node);
std::string YamlString(const YamlAt& at, const YAML::Node& node);

}  // namespace rehearse::core
