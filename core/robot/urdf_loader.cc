#include "core/robot/urdf_loader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>
#include <Eigen/Eigenvalues>

namespace rehearse::core {
namespace fs = std::filesystem;
namespace {

// Collects urdfdom's console messages during one parse so they can go into our exception
// instead of onto stderr.
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

// console_bridge has one global handler; loads that parse concurrently take turns.
std::mutex& ParseMutex() {
  static std::mutex mutex;
  return mutex;
}

std::string Quote(const std::string& s) { return "'" + s + "'"; }

std::string FormatNumber(double v) {
  std::ostringstream out;
  out.precision(9);
  out << v;
  return out.str();
}

// Where each <link> and <joint> element sits in the file, so messages can carry line numbers
// and joints can be ordered as the author wrote them.
struct ElementIndex {
  std::unordered_map<std::string, int> link_line;
  std::unordered_map<std::string, int> joint_line;
  std::unordered_map<std::string, int> joint_order;
};

class Loader {
 public:
  Loader(const std::string& xml, const std::string& source, const UrdfLoadOptions& options)
      : xml_(xml), source_(source), options_(options) {
    source_dir_ = fs::absolute(fs::path(source)).parent_path();
  }

  LoadedRobot Load() {
    IndexElements();
    urdf::ModelInterfaceSharedPtr urdf = Parse();
    BuildTree(*urdf);
    ValidateAndConvert(*urdf);
    std::vector<Marker> markers = LoadMarkers();
    LoadedRobot out;
    out.model = std::make_shared<const RobotModel>(urdf->getName(), source_, std::move(links_),
                                                   std::move(joints_), std::move(markers));
    out.report = std::move(report_);
    return out;
  }

 private:
  // Every message starts with the file (and line, where known): "robot.urdf:12: <link ...>".
  [[noreturn]] static void Fail(const std::string& message) { throw std::runtime_error(message); }

  std::string LinkWhere(const std::string& name) const {
    auto it = index_.link_line.find(name);
    const std::string line = it == index_.link_line.end() ? "" : ":" + std::to_string(it->second);
    return source_ + line + ": <link name=" + Quote(name) + ">";
  }

  std::string JointWhere(const std::string& name) const {
    auto it = index_.joint_line.find(name);
    const std::string line = it == index_.joint_line.end() ? "" : ":" + std::to_string(it->second);
    return source_ + line + ": <joint name=" + Quote(name) + ">";
  }

  void IndexElements() {
    tinyxml2::XMLDocument doc;
    if (doc.Parse(xml_.data(), xml_.size()) != tinyxml2::XML_SUCCESS) {
      Fail(source_ + ":" + std::to_string(doc.ErrorLineNum()) +
           ": malformed XML: " + doc.ErrorStr());
    }
    const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
    if (robot == nullptr) Fail(source_ + ": expected a <robot> root element");
    int order = 0;
    for (const tinyxml2::XMLElement* e = robot->FirstChildElement(); e != nullptr;
         e = e->NextSiblingElement()) {
      const char* name = e->Attribute("name");
      if (name == nullptr) continue;
      if (std::string_view(e->Name()) == "link") index_.link_line[name] = e->GetLineNum();
      if (std::string_view(e->Name()) == "joint") {
        index_.joint_line[name] = e->GetLineNum();
        index_.joint_order[name] = order++;
      }
    }
  }

  // urdfdom names the element as "joint [NAME]" or "link [NAME]": turn that into our
  // "file:line: <joint name='NAME'>" prefix when we can.
  std::string WhereFromUrdfdomMessage(const std::string& message) const {
    for (const std::string kind : {"joint", "link"}) {
      const std::string marker = kind + " [";
      const size_t at = message.find(marker);
      if (at == std::string::npos) continue;
      const size_t end = message.find(']', at);
      if (end == std::string::npos) continue;
      const std::string name = message.substr(at + marker.size(), end - at - marker.size());
      return kind == "joint" ? JointWhere(name) : LinkWhere(name);
    }
    return source_;
  }

  urdf::ModelInterfaceSharedPtr Parse() {
    std::lock_guard<std::mutex> lock(ParseMutex());
    CapturingOutputHandler handler;
    console_bridge::useOutputHandler(&handler);
    urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml_);
    console_bridge::restorePreviousOutputHandler();
    if (!model) {
      std::string why;
      for (const std::string& m : handler.messages) why += (why.empty() ? "" : "; ") + m;
      if (why.empty()) why = "no reason given";
      Fail(WhereFromUrdfdomMessage(why) + ": urdfdom refused it: " + why);
    }
    return model;
  }

  // Orders links depth-first from the root, children in the order their joints appear in
  // the file, so q follows the author's joint order within each branch.
  void BuildTree(const urdf::ModelInterface& urdf) {
    urdf::LinkConstSharedPtr root = urdf.getRoot();
    if (!root) Fail(source_ + ": no root link");
    std::function<void(const urdf::LinkConstSharedPtr&, int)> visit =
        [&](const urdf::LinkConstSharedPtr& link, int parent_joint) {
          const int index = static_cast<int>(ordered_links_.size());
          ordered_links_.push_back(link);
          link_index_[link->name] = index;
          parent_joint_of_link_.push_back(parent_joint);
          std::vector<urdf::JointSharedPtr> children = link->child_joints;
          std::sort(children.begin(), children.end(), [&](const auto& a, const auto& b) {
            return index_.joint_order[a->name] < index_.joint_order[b->name];
          });
          for (const urdf::JointSharedPtr& joint : children) {
            const int joint_index = static_cast<int>(ordered_joints_.size());
            ordered_joints_.push_back(joint);
            urdf::LinkConstSharedPtr child = urdf.getLink(joint->child_link_name);
            if (!child) Fail(JointWhere(joint->name) + ": child link not found");
            visit(child, joint_index);
          }
        };
    visit(root, -1);
  }

  void RequireFinite(double v, const std::string& where, const std::string& what) const {
    if (!std::isfinite(v))
      Fail(where + ": " + what + " must be a finite number, found " + FormatNumber(v));
  }

  Eigen::Isometry3d ToIsometry(const urdf::Pose& pose, const std::string& where,
                               const std::string& what) const {
    const urdf::Vector3& p = pose.position;
    const urdf::Rotation& r = pose.rotation;
    for (double v : {p.x, p.y, p.z}) RequireFinite(v, where, what + " xyz");
    for (double v : {r.w, r.x, r.y, r.z}) RequireFinite(v, where, what + " rpy");
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(p.x, p.y, p.z);
    X.linear() = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
    return X;
  }

  // Resolves a mesh filename to an existing absolute path, or refuses it.
  std::string ResolveMesh(const std::string& filename, const std::string& where) const {
    fs::path resolved;
    const std::string kPackage = "package://";
    const std::string kFile = "file://";
    if (filename.rfind(kPackage, 0) == 0) {
      const std::string rest = filename.substr(kPackage.size());
      const size_t slash = rest.find('/');
      if (slash == std::string::npos || slash == 0) {
        Fail(where + ": mesh " + Quote(filename) + ": expected package://NAME/PATH");
      }
      const std::string package = rest.substr(0, slash);
      const std::string relative = rest.substr(slash + 1);
      const fs::path package_dir = FindPackage(package, filename, where);
      resolved = package_dir / relative;
    } else if (filename.rfind(kFile, 0) == 0) {
      resolved = filename.substr(kFile.size());
    } else {
      resolved = fs::path(filename).is_absolute() ? fs::path(filename) : source_dir_ / filename;
    }
    resolved = resolved.lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(resolved, ec)) {
      Fail(where + ": mesh " + Quote(filename) + " resolved to " + Quote(resolved.string()) +
           ", which does not exist");
    }
    return resolved.string();
  }

  fs::path FindPackage(const std::string& package, const std::string& filename,
                       const std::string& where) const {
    auto it = options_.packages.find(package);
    if (it != options_.packages.end()) return fs::absolute(it->second);
    std::error_code ec;
    if (options_.search_parent_folders) {
      for (fs::path dir = source_dir_;; dir = dir.parent_path()) {
        if (dir.filename() == package) return dir;
        if (fs::is_directory(dir / package, ec)) return dir / package;
        if (PackageXmlNames(dir / "package.xml", package)) return dir;
        if (dir == dir.parent_path()) break;
      }
    }
    Fail(where + ": mesh " + Quote(filename) + ": unknown package " + Quote(package) +
         " (not given with --package " + package + "=DIR" +
         (options_.search_parent_folders ? ", and not found in the URDF's parent folders)" : ")"));
  }

  static bool PackageXmlNames(const fs::path& path, const std::string& package) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return false;
    tinyxml2::XMLDocument doc;
    if (doc.LoadFile(path.string().c_str()) != tinyxml2::XML_SUCCESS) return false;
    const tinyxml2::XMLElement* root = doc.FirstChildElement("package");
    const tinyxml2::XMLElement* name = root ? root->FirstChildElement("name") : nullptr;
    return name != nullptr && name->GetText() != nullptr && package == name->GetText();
  }

  Geometry ConvertGeometry(const urdf::GeometrySharedPtr& geometry, const urdf::Pose& origin,
                           const std::string& where) const {
    if (!geometry) Fail(where + ": missing <geometry>");
    Geometry g;
    g.X_link_shape = ToIsometry(origin, where, "origin");
    auto require_positive = [&](double v, const std::string& what) {
      RequireFinite(v, where, what);
      if (v <= 0.0) Fail(where + ": " + what + " must be > 0, found " + FormatNumber(v));
    };
    switch (geometry->type) {
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(*geometry);
        g.type = ShapeType::kBox;
        g.box_size_m = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
        for (int i = 0; i < 3; ++i) require_positive(g.box_size_m[i], "box size");
        break;
      }
      case urdf::Geometry::SPHERE: {
        g.type = ShapeType::kSphere;
        g.radius_m = static_cast<const urdf::Sphere&>(*geometry).radius;
        require_positive(g.radius_m, "sphere radius");
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(*geometry);
        g.type = ShapeType::kCylinder;
        g.radius_m = cylinder.radius;
        g.length_m = cylinder.length;
        require_positive(g.radius_m, "cylinder radius");
        require_positive(g.length_m, "cylinder length");
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& mesh = static_cast<const urdf::Mesh&>(*geometry);
        g.type = ShapeType::kMesh;
        g.mesh_filename = mesh.filename;
        g.mesh_scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
        for (int i = 0; i < 3; ++i) require_positive(g.mesh_scale[i], "mesh scale");
        g.mesh_path = ResolveMesh(mesh.filename, where);
        break;
      }
    }
    return g;
  }

  void ConvertInertial(const urdf::Inertial& in, const std::string& where, Link* link) const {
    RequireFinite(in.mass, where, "inertial mass");
    for (double v : {in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz}) {
      RequireFinite(v, where, "inertia");
    }
    if (in.mass < 0.0) Fail(where + ": inertial mass must be >= 0, found " + FormatNumber(in.mass));
    const Eigen::Isometry3d X_link_inertial = ToIsometry(in.origin, where, "inertial origin");
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    link->has_inertial = true;
    link->inertial.mass_kg = in.mass;
    link->inertial.p_link_com = X_link_inertial.translation();
    link->inertial.I_com_link = X_link_inertial.linear() * I * X_link_inertial.linear().transpose();
    if (in.mass > 0.0) {
      const Eigen::Vector3d moments =
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
      if (moments.minCoeff() <= 0.0) {
        Fail(where + ": inertia must be positive definite, found principal moments " +
             FormatNumber(moments[0]) + ", " + FormatNumber(moments[1]) + ", " +
             FormatNumber(moments[2]) + " kg*m^2");
      }
      // Principal moments of a real body satisfy a + b >= c; allow rounding in the file.
      const double tolerance = 1e-6 * moments.sum();
      if (moments[0] + moments[1] < moments[2] - tolerance) {
        Fail(where + ": inertia breaks the triangle inequality: principal moments " +
             FormatNumber(moments[0]) + " + " + FormatNumber(moments[1]) + " < " +
             FormatNumber(moments[2]) + " kg*m^2");
      }
    }
  }

  void ConvertLinks() {
    for (const urdf::LinkConstSharedPtr& in : ordered_links_) {
      Link link;
      link.name = in->name;
      link.parent_joint = parent_joint_of_link_[links_.size()];
      const std::string where = LinkWhere(in->name);
      if (in->inertial) ConvertInertial(*in->inertial, where, &link);
      for (const urdf::CollisionSharedPtr& c : in->collision_array) {
        link.collisions.push_back(ConvertGeometry(c->geometry, c->origin, where + " <collision>"));
      }
      for (const urdf::VisualSharedPtr& v : in->visual_array) {
        Geometry g = ConvertGeometry(v->geometry, v->origin, where + " <visual>");
        if (v->material) {
          const urdf::Color& c = v->material->color;
          g.rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
        }
        link.visuals.push_back(std::move(g));
      }
      if (!in->inertial && link.parent_joint >= 0) {
        report_.notes.push_back("link " + Quote(in->name) + " has no <inertial> (massless)");
      }
      links_.push_back(std::move(link));
    }
  }

  void ConvertJoints() {
    int q_index = 0;
    const LimitDefaults& defaults = options_.limit_defaults;
    for (const urdf::JointSharedPtr& in : ordered_joints_) {
      const std::string where = JointWhere(in->name);
      Joint joint;
      joint.name = in->name;
      switch (in->type) {
        case urdf::Joint::REVOLUTE:
          joint.type = JointType::kRevolute;
          break;
        case urdf::Joint::CONTINUOUS:
          joint.type = JointType::kContinuous;
          break;
        case urdf::Joint::PRISMATIC:
          joint.type = JointType::kPrismatic;
          break;
        case urdf::Joint::FIXED:
          joint.type = JointType::kFixed;
          break;
        case urdf::Joint::FLOATING:
        case urdf::Joint::PLANAR:
        case urdf::Joint::UNKNOWN:
          Fail(where +
               ": joint type must be revolute, continuous, prismatic or fixed (a "
               "floating base is chosen when simulating; use chained revolute joints "
               "for multi-axis joints)");
      }
      joint.parent_link = link_index_.at(in->parent_link_name);
      joint.child_link = link_index_.at(in->child_link_name);
      joint.X_parent_joint = ToIsometry(in->parent_to_joint_origin_transform, where, "origin");
      if (joint.type != JointType::kFixed) {
        const Eigen::Vector3d axis(in->axis.x, in->axis.y, in->axis.z);
        for (int i = 0; i < 3; ++i) RequireFinite(axis[i], where, "axis");
        if (axis.norm() < 1e-9) {
          Fail(where + ": axis must be non-zero, found (" + FormatNumber(axis.x()) + " " +
               FormatNumber(axis.y()) + " " + FormatNumber(axis.z()) + ")");
        }
        if (std::abs(axis.norm() - 1.0) > 1e-6) {
          report_.notes.push_back("joint " + Quote(in->name) + ": axis normalised (length " +
                                  FormatNumber(axis.norm()) + ")");
        }
        joint.axis = axis.normalized();
        joint.q_index = q_index++;
      }
      ConvertLimits(*in, where, defaults, &joint);
      joints_.push_back(std::move(joint));
    }
    // Mimic joints refer to others by name: resolve once all joints exist.
    for (size_t j = 0; j < joints_.size(); ++j) {
      const urdf::JointSharedPtr& in = ordered_joints_[j];
      if (!in->mimic || joints_[j].type == JointType::kFixed) continue;
      const std::string where = JointWhere(in->name);
      int source = -1;
      for (size_t k = 0; k < joints_.size(); ++k) {
        if (joints_[k].name == in->mimic->joint_name) source = static_cast<int>(k);
      }
      if (source < 0 || joints_[static_cast<size_t>(source)].q_index < 0 ||
          source == static_cast<int>(j)) {
        Fail(where + ": <mimic joint=" + Quote(in->mimic->joint_name) +
             ">: expected another moving joint of this robot");
      }
      RequireFinite(in->mimic->multiplier, where, "mimic multiplier");
      RequireFinite(in->mimic->offset, where, "mimic offset");
      joints_[j].mimic = Mimic{source, in->mimic->multiplier, in->mimic->offset};
      report_.notes.push_back("joint " + Quote(in->name) + " mimics " +
                              Quote(in->mimic->joint_name));
    }
  }

  void ConvertLimits(const urdf::Joint& in, const std::string& where, const LimitDefaults& defaults,
                     Joint* joint) {
    if (joint->type == JointType::kFixed) return;
    const bool prismatic = joint->type == JointType::kPrismatic;
    double velocity = 0.0;
    double effort = 0.0;
    if (in.limits) {
      RequireFinite(in.limits->lower, where, "limit lower");
      RequireFinite(in.limits->upper, where, "limit upper");
      RequireFinite(in.limits->velocity, where, "limit velocity");
      RequireFinite(in.limits->effort, where, "limit effort");
      velocity = in.limits->velocity;
      effort = in.limits->effort;
      if (velocity < 0.0)
        Fail(where + ": limit velocity must be >= 0, found " + FormatNumber(velocity));
      if (effort < 0.0) Fail(where + ": limit effort must be >= 0, found " + FormatNumber(effort));
    }
    if (joint->type == JointType::kContinuous) {
      joint->lower = -std::numeric_limits<double>::infinity();
      joint->upper = std::numeric_limits<double>::infinity();
    } else {
      // urdfdom refuses revolute and prismatic joints without <limit>.
      joint->lower = in.limits->lower;
      joint->upper = in.limits->upper;
      if (joint->lower > joint->upper) {
        Fail(where + ": limit lower must be <= upper, found lower " + FormatNumber(joint->lower) +
             " > upper " + FormatNumber(joint->upper));
      }
    }
    const std::string unit_v = prismatic ? " m/s" : " rad/s";
    const std::string unit_e = prismatic ? " N" : " N*m";
    joint->velocity_limit = velocity;
    joint->effort_limit = effort;
    if (velocity == 0.0) {
      joint->velocity_limit =
          prismatic ? defaults.prismatic_velocity_m_s : defaults.revolute_velocity_rad_s;
      joint->velocity_defaulted = true;
      report_.defaulted.push_back(in.name + ": velocity limit not given (0) -> default " +
                                  FormatNumber(joint->velocity_limit) + unit_v);
    }
    if (effort == 0.0) {
      joint->effort_limit = prismatic ? defaults.prismatic_effort_n : defaults.revolute_effort_nm;
      joint->effort_defaulted = true;
      report_.defaulted.push_back(in.name + ": effort limit not given (0) -> default " +
                                  FormatNumber(joint->effort_limit) + unit_e);
    }
  }

  // A moving link needs mass; a massless frame link fixed to it may carry the mass instead,
  // so check the mass of the rigid body the link belongs to after fixed joints are merged.
  void CheckMovingMass() const {
    std::vector<double> body_mass(links_.size(), 0.0);
    std::vector<int> body_of(links_.size(), 0);
    for (size_t l = 0; l < links_.size(); ++l) {
      const int joint = links_[l].parent_joint;
      body_of[l] =
          (joint >= 0 && joints_[static_cast<size_t>(joint)].type == JointType::kFixed)
              ? body_of[static_cast<size_t>(joints_[static_cast<size_t>(joint)].parent_link)]
              : static_cast<int>(l);
      body_mass[static_cast<size_t>(body_of[l])] += links_[l].inertial.mass_kg;
    }
    for (size_t l = 0; l < links_.size(); ++l) {
      const int joint = links_[l].parent_joint;
      if (joint < 0 || joints_[static_cast<size_t>(joint)].type == JointType::kFixed) continue;
      if (body_mass[l] <= 0.0) {
        const std::string found =
            links_[l].has_inertial ? FormatNumber(links_[l].inertial.mass_kg) : "no <inertial>";
        Fail(LinkWhere(links_[l].name) + ": mass must be > 0 on a link moved by joint " +
             Quote(joints_[static_cast<size_t>(joint)].name) + ", found " + found);
      }
    }
  }

  void ValidateAndConvert(const urdf::ModelInterface& /*urdf*/) {
    ConvertLinks();
    ConvertJoints();
    for (size_t j = 0; j < joints_.size(); ++j) {
      links_[static_cast<size_t>(joints_[j].parent_link)].child_joints.push_back(
          static_cast<int>(j));
    }
    CheckMovingMass();
  }

  std::vector<Marker> LoadMarkers() {
    fs::path path = options_.markers_path;
    if (path.empty()) {
      path = source_dir_ / "markers.yaml";
      std::error_code ec;
      if (!fs::is_regular_file(path, ec)) return {};
    }
    const std::string file = path.string();
    auto fail = [&](const YAML::Node& node, const std::string& message) {
      const YAML::Mark mark = node.Mark();
      throw std::runtime_error(file + ":" + std::to_string(mark.line + 1) + ": " + message);
    };
    YAML::Node root;
    try {
      root = YAML::LoadFile(file);
    } catch (const YAML::BadFile&) {
      throw std::runtime_error(file + ": cannot open markers file");
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(file + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
    }
    if (!root.IsMap() || !root["markers"] || !root["markers"].IsSequence()) {
      throw std::runtime_error(file + ": expected a map with a 'markers' list");
    }
    std::vector<Marker> markers;
    for (const YAML::Node& entry : root["markers"]) {
      if (!entry.IsMap()) fail(entry, "expected a marker {name, link, position}");
      for (const auto& kv : entry) {
        const std::string key = kv.first.as<std::string>();
        if (key != "name" && key != "link" && key != "position") {
          fail(kv.first, "unknown key " + Quote(key) + " (expected name, link, position)");
        }
      }
      Marker marker;
      if (!entry["name"] || !entry["link"]) fail(entry, "marker needs 'name' and 'link'");
      marker.name = entry["name"].as<std::string>();
      const std::string link = entry["link"].as<std::string>();
      marker.link = -1;
      for (size_t l = 0; l < links_.size(); ++l) {
        if (links_[l].name == link) marker.link = static_cast<int>(l);
      }
      if (marker.link < 0) {
        fail(entry["link"], "marker " + Quote(marker.name) + ": unknown link " + Quote(link));
      }
      for (const Marker& other : markers) {
        if (other.name == marker.name) fail(entry, "duplicate marker " + Quote(marker.name));
      }
      if (const YAML::Node position = entry["position"]) {
        if (!position.IsSequence() || position.size() != 3) {
          fail(position, "marker " + Quote(marker.name) + ": position must be [x, y, z]");
        }
        for (int i = 0; i < 3; ++i) {
          try {
            marker.p_link_marker[i] = position[static_cast<size_t>(i)].as<double>();
          } catch (const YAML::Exception&) {
            fail(position, "marker " + Quote(marker.name) + ": position must hold numbers");
          }
          if (!std::isfinite(marker.p_link_marker[i])) {
            fail(position, "marker " + Quote(marker.name) + ": position must be finite");
          }
        }
      }
      markers.push_back(std::move(marker));
    }
    report_.notes.push_back("markers: " + std::to_string(markers.size()) + " from " + file);
    return markers;
  }

  const std::string& xml_;
  const std::string source_;
  const UrdfLoadOptions& options_;
  fs::path source_dir_;
  ElementIndex index_;
  std::vector<urdf::LinkConstSharedPtr> ordered_links_;
  std::vector<urdf::JointSharedPtr> ordered_joints_;
  std::vector<int> parent_joint_of_link_;
  std::unordered_map<std::string, int> link_index_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  UrdfLoadReport report_;
};

}  // namespace

LoadedRobot LoadRobotModelFromString(const std::string& urdf_xml, const std::string& source_name,
                                     const UrdfLoadOptions& options) {
  return Loader(urdf_xml, source_name, options).Load();
}

LoadedRobot LoadRobotModel(const std::string& urdf_path, const UrdfLoadOptions& options) {
  std::ifstream in(urdf_path, std::ios::binary);
  if (!in) {
    std::error_code ec;
    const bool exists = fs::exists(urdf_path, ec);
    throw std::runtime_error(urdf_path + ": cannot open URDF (" +
                             (exists ? "not readable" : "no such file") + ")");
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return LoadRobotModelFromString(buffer.str(), urdf_path, options);
}

std::pair<std::string, std::string> ParsePackageMapping(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw std::invalid_argument("--package: expected NAME=DIR, found " + Quote(text));
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

}  // namespace rehearse::core
