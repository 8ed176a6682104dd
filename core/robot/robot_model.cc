#include "core/robot/robot_model.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <iostream>

namespace rehearse::core {
namespace {

// Aborts on a broken structural invariant: the loader guarantees these, so a failure is a
// programming error, not bad user input.
void Require(bool condition, const char* what) {
  if (!condition) {
    std::cerr << "RobotModel invariant violated: " << what << "\n";
    std::abort();
  }
}

}  // namespace

std::string_view JointTypeName(JointType type) {
  switch (type) {
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
    case JointType::kFixed:
      return "fixed";
  }
  return "?";
}

std::string_view ShapeTypeName(ShapeType type) {
  switch (type) {
    case ShapeType::kBox:
      return "box";
    case ShapeType::kCylinder:
      return "cylinder";
    case ShapeType::kSphere:
      return "sphere";
    case ShapeType::kMesh:
      return "mesh";
  }
  return "?";
}

RobotModel::RobotModel(std::string name, std::string source_path, std::vector<Link> links,
                       std::vector<Joint> joints, std::vector<Marker> markers)
    : name_(std::move(name)),
      source_path_(std::move(source_path)),
      links_(std::move(links)),
      joints_(std::move(joints)),
      markers_(std::move(markers)) {
  Require(!links_.empty(), "at least one link");
  Require(links_[0].parent_joint == -1, "links[0] is the root");
  const int num_links = static_cast<int>(links_.size());
  for (size_t j = 0; j < joints_.size(); ++j) {
    const Joint& joint = joints_[j];
    Require(joint.parent_link >= 0 && joint.parent_link < num_links, "joint parent in range");
    Require(joint.child_link == static_cast<int>(j) + 1, "joints[j] is the joint of links[j+1]");
    Require(joint.parent_link < joint.child_link, "parent link before child link");
    Require(links_[static_cast<size_t>(joint.child_link)].parent_joint == static_cast<int>(j),
            "child link points back to its joint");
    if (joint.type == JointType::kFixed) {
      Require(joint.q_index == -1, "fixed joints have no coordinate");
    } else {
      Require(joint.q_index == static_cast<int>(q_joints_.size()), "q indices in joint order");
      q_joints_.push_back(static_cast<int>(j));
    }
  }
  Require(joints_.size() + 1 == links_.size(), "one joint per non-root link");
  for (const Joint& joint : joints_) {
    if (joint.mimic) {
      Require(joint.type != JointType::kFixed, "mimic joints move");
      const int source = joint.mimic->source_joint;
      Require(source >= 0 && source < static_cast<int>(joints_.size()) &&
                  joints_[static_cast<size_t>(source)].q_index >= 0,
              "mimic source is a moving joint");
    }
  }
  for (const Marker& marker : markers_) {
    Require(marker.link >= 0 && marker.link < num_links, "marker link in range");
  }
}

std::vector<std::string> RobotModel::position_names() const {
  std::vector<std::string> names;
  names.reserve(q_joints_.size());
  for (int j : q_joints_) names.push_back(joints_[static_cast<size_t>(j)].name);
  return names;
}

namespace {
template <typename T>
int FindByName(const std::vector<T>& items, std::string_view name) {
  for (size_t i = 0; i < items.size(); ++i) {
    if (items[i].name == name) return static_cast<int>(i);
  }
  return -1;
}
}  // namespace

int RobotModel::FindLink(std::string_view name) const { return FindByName(links_, name); }
int RobotModel::FindJoint(std::string_view name) const { return FindByName(joints_, name); }
int RobotModel::FindMarker(std::string_view name) const { return FindByName(markers_, name); }

int RobotModel::FindPosition(std::string_view joint_name) const {
  const int j = FindJoint(joint_name);
  return j < 0 ? -1 : joints_[static_cast<size_t>(j)].q_index;
}

double RobotModel::total_mass_kg() const {
  double mass = 0.0;
  for (const Link& link : links_) mass += link.inertial.mass_kg;
  return mass;
}

namespace {
template <typename Field>
Eigen::VectorXd PerCoordinate(const std::vector<Joint>& joints, const std::vector<int>& q_joints,
                              Field field) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(q_joints.size()));
  for (size_t k = 0; k < q_joints.size(); ++k) {
    out[static_cast<Eigen::Index>(k)] = field(joints[static_cast<size_t>(q_joints[k])]);
  }
  return out;
}
}  // namespace

Eigen::VectorXd RobotModel::lower_limits() const {
  return PerCoordinate(joints_, q_joints_, [](const Joint& j) { return j.lower; });
}
Eigen::VectorXd RobotModel::upper_limits() const {
  return PerCoordinate(joints_, q_joints_, [](const Joint& j) { return j.upper; });
}
Eigen::VectorXd RobotModel::velocity_limits() const {
  return PerCoordinate(joints_, q_joints_, [](const Joint& j) { return j.velocity_limit; });
}
Eigen::VectorXd RobotModel::effort_limits() const {
  return PerCoordinate(joints_, q_joints_, [](const Joint& j) { return j.effort_limit; });
}

Eigen::VectorXd RobotModel::default_positions() const {
  Eigen::VectorXd q = PerCoordinate(
      joints_, q_joints_, [](const Joint& j) { return std::clamp(0.0, j.lower, j.upper); });
  EnforceMimic(&q);
  return q;
}

void RobotModel::EnforceMimic(Eigen::VectorXd* q) const {
  assert(q != nullptr && q->size() == num_positions());
  for (const Joint& joint : joints_) {
    if (!joint.mimic) continue;
    const Joint& source = joints_[static_cast<size_t>(joint.mimic->source_joint)];
    (*q)[joint.q_index] = joint.mimic->multiplier * (*q)[source.q_index] + joint.mimic->offset;
  }
}

bool RobotModel::IsAncestor(int ancestor, int link) const {
  while (link >= 0) {
    if (link == ancestor) return true;
    const int joint = links_[static_cast<size_t>(link)].parent_joint;
    if (joint < 0) return false;
    link = joints_[static_cast<size_t>(joint)].parent_link;
  }
  return false;
}

}  // namespace rehearse::core
