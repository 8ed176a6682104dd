#include "core/behaviour/yaml_input.h"

#include <cmath>
#include <stdexcept>

namespace rehearse::core {

YamlAt YamlAt::Child(const std::string& name) const {
  return {file, key.empty() ? name : key + "." + name};
}

YamlAt YamlAt::Item(size_t index) const { return {file, key + "[" + std::to_string(index) + "]"}; }

YAML::Node LoadYamlFile(const std::string& path, const std::string& what) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot open " + what);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

void YamlFail(const YamlAt& at, const YAML::Node& node, const std::string& message) {
  const int line = node.Mark().line >= 0 ? node.Mark().line + 1 : 1;
  throw std::runtime_error(at.file + ":" + std::to_string(line) + ": key '" + at.key +
                           "': " + message);
}

std::string YamlFound(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "nothing";
}

void YamlCheckMap(const YamlAt& at, const YAML::Node& node, const std::set<std::string>& allowed) {
  if (!node.IsMap()) YamlFail(at, node, "expected a map, found " + YamlFound(node));
  for (const auto& kv : node) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : YamlFound(kv.first);
    if (allowed.count(key) == 0) {
      std::string known;
      for (const std::string& k : allowed) known += (known.empty() ? "" : ", ") + k;
      YamlFail(at.Child(key), kv.first, "unknown key (expected one of " + known + ")");
    }
  }
}

double YamlNumber(const YamlAt& at, const YAML::Node& node) {
  double v = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, v) || !std::isfinite(v)) {
    YamlFail(at, node, "expected a finite number, found " + YamlFound(node));
  }
  return v;
}

double YamlPositiveNumber(const YamlAt& at, const YAML::Node& node) {
  const double v = YamlNumber(at, node);
  if (!(v > 0.0)) YamlFail(at, node, "expected a positive number, found " + YamlFound(node));
  return v;
}

long long YamlInteger(const YamlAt& at, const YAML::Node& node) {
  long long v = 0;
  if (!node.IsScalar() || !YAML::convert<long long>::decode(node, v)) {
    YamlFail(at, node, "expected an integer, found " + YamlFound(node));
  }
  return v;
}

std::string YamlString(const YamlAt& at, const YAML::Node& node) {
  if (!node.IsScalar()) YamlFail(at, node, "expected text, found " + YamlFound(node));
  return node.Scalar();
}

}  // namespace rehearse::core
