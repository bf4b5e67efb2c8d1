#include "urdf_loader.hpp"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>

#include "urdf_numbers.hpp"

namespace tauguard::model {
namespace {

/// Collects urdfdom's error and warning messages (it reports through console_bridge)
/// so that they can be put into our exception instead of going to stderr.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

std::mutex g_console_mutex;

/// Pose of a URDF <origin xyz rpy>.
SE3 toSE3(const Vector3& xyz, const Vector3& rpy) {
  SE3 X;
  X.R = rotationFromRpy(rpy);
  X.p = xyz;
  return X;
}

/// Mass properties accumulated in a body frame as (m, h = m c, I about the body origin), so
/// that fixed-attached links simply add up.
struct InertiaSum {
  double m = 0.0;
  Vector3 h = Vector3::Zero();
  Matrix3 I_O = Matrix3::Zero();

  void add(double mass, const Vector3& c, const Matrix3& I_com) {
    m += mass;
    h += mass * c;
    I_O += I_com + mass * (c.squaredNorm() * Matrix3::Identity() - c * c.transpose());
  }
  Inertia toInertia() const {
    Inertia I;
    I.mass = m;
    if (m > 0.0) {
      I.com = h / m;
      I.I_com = I_O - m * (I.com.squaredNorm() * Matrix3::Identity() - I.com * I.com.transpose());
    }
    return I;
  }
};

struct XmlIndex {
  std::map<std::string, int> joint_order;  // joint name -> position in the file
  std::map<std::string, int> joint_line;
  std::map<std::string, int> link_line;
  UrdfNumbers numbers;  // every number tauguard uses, read strictly
};

class Builder {
 public:
  Builder(const urdf::ModelInterface& urdf, const XmlIndex& xml, std::string source)
      : urdf_(urdf), xml_(xml), source_(std::move(source)) {}

  Model build() {
    model_.name = urdf_.getName();
    model_.source = source_;
    auto root = urdf_.getRoot();
    if (!root) fail("", "the robot has no root link");
    model_.root_link = root->name;
    visit(root, -1, SE3::Identity());
    model_.nv = static_cast<int>(model_.joints.size());
    model_.inertia.resize(model_.nv);
    for (int k = 0; k < model_.nv; ++k) model_.inertia[k] = sums_[k].toInertia();
    model_.baseMass = base_sum_.m;
    model_.depth.resize(model_.nv);
    for (int k = 0; k < model_.nv; ++k)
      model_.depth[k] = model_.parent[k] < 0 ? 0 : model_.depth[model_.parent[k]] + 1;
    checkSubtreeMasses();
    return std::move(model_);
  }

 private:
  [[noreturn]] void fail(const std::string& element, const std::string& reason) const {
    throw ModelError(source_ + ": " + (element.empty() ? "" : element + ": ") + reason);
  }
  std::string jointElement(const std::string& name) const {
    auto it = xml_.joint_line.find(name);
    return (it != xml_.joint_line.end() ? "line " + std::to_string(it->second) + ": " : "") +
           "<joint name=\"" + name + "\">";
  }
  std::string linkElement(const std::string& name) const {
    auto it = xml_.link_line.find(name);
    return (it != xml_.link_line.end() ? "line " + std::to_string(it->second) + ": " : "") +
           "<link name=\"" + name + "\">";
  }

  void addLinkInertia(const urdf::Link& link, int body, const SE3& X_body_link) {
    const auto it = xml_.numbers.inertial.find(link.name);
    if (it == xml_.numbers.inertial.end()) return;  // no <inertial>: massless link
    if (!link.inertial)
      fail(linkElement(link.name) + " <inertial>",
           "urdfdom dropped this <inertial> although its numbers read well");
    const InertialNumbers& in = it->second;
    Matrix3 I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!I.allFinite())
      fail(linkElement(link.name) + " <inertial><inertia>", "inertia has non-finite entries");
    const double scale = std::max(1.0, I.cwiseAbs().maxCoeff());
    const Eigen::SelfAdjointEigenSolver<Matrix3> eig(I);
    const Vector3 lambda = eig.eigenvalues();
    if (lambda.minCoeff() < -1e-12 * scale)
      fail(linkElement(link.name) + " <inertial><inertia>",
           "inertia is not positive semi-definite (smallest principal moment " +
               std::to_string(lambda.minCoeff()) + ")");
    if (lambda[0] + lambda[1] < lambda[2] * (1.0 - 1e-9))
      model_.warnings.push_back(linkElement(link.name) +
                                ": principal moments violate the triangle inequality A + B >= C (" +
                                std::to_string(lambda[0]) + ", " + std::to_string(lambda[1]) +
                                ", " + std::to_string(lambda[2]) + "); used as given");
    const SE3 X_link_inertial = toSE3(in.xyz, in.rpy);
    const SE3 X_body_inertial = X_body_link * X_link_inertial;
    const Matrix3 I_body = X_body_inertial.R * I * X_body_inertial.R.transpose();
    (body < 0 ? base_sum_ : sums_[body]).add(in.mass, X_body_inertial.p, I_body);
  }

  void visit(const urdf::LinkConstSharedPtr& link, int body, const SE3& X_body_link) {
    model_.links.push_back({link->name, body, X_body_link});
    addLinkInertia(*link, body, X_body_link);

    std::vector<urdf::JointSharedPtr> children = link->child_joints;
    std::sort(children.begin(), children.end(),
              [&](const auto& a, const auto& b) { return order(a->name) < order(b->name); });
    for (const auto& joint : children) {
      auto child = urdf_.getLink(joint->child_link_name);
      if (!child)
        fail(jointElement(joint->name),
             "child link '" + joint->child_link_name + "' does not exist");
      const auto numbers = xml_.numbers.joints.find(joint->name);
      if (numbers == xml_.numbers.joints.end())
        fail(jointElement(joint->name), "not found in the XML");
      const JointNumbers& jn = numbers->second;
      const SE3 X_body_joint = X_body_link * toSE3(jn.xyz, jn.rpy);
      switch (joint->type) {
        case urdf::Joint::FIXED:
          visit(child, body, X_body_joint);
          break;
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
        case urdf::Joint::PRISMATIC: {
          const int k = static_cast<int>(model_.joints.size());
          JointInfo info;
          info.name = joint->name;
          info.parent_link = link->name;
          info.child_link = child->name;
          info.type =
              joint->type == urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
          info.continuous = joint->type == urdf::Joint::CONTINUOUS;
          const double inf = std::numeric_limits<double>::infinity();
          info.lower = info.continuous ? -inf : (jn.has_limit ? jn.lower : -inf);
          info.upper = info.continuous ? inf : (jn.has_limit ? jn.upper : inf);
          if (jn.has_limit) {
            info.velocity_limit = jn.velocity;
            info.effort_limit = jn.effort;
          }
          if (!info.continuous && info.lower > info.upper)
            fail(jointElement(joint->name) + " <limit>",
                 "lower limit " + std::to_string(info.lower) + " is above upper limit " +
                     std::to_string(info.upper));
          info.damping = jn.damping;
          info.friction = jn.friction;
          if (jn.has_mimic) info.mimic = jn.mimic_joint;
          const Vector3 axis = jn.axis;  // finite and non-zero (urdf_numbers.cpp)
          model_.joints.push_back(info);
          model_.parent.push_back(body);
          model_.X_parent_joint.push_back(X_body_joint);
          model_.axis.push_back(axis.normalized());
          sums_.emplace_back();
          visit(child, k, SE3::Identity());
          break;
        }
        case urdf::Joint::FLOATING:
          fail(jointElement(joint->name),
               "joint type 'floating' is not supported (supported: revolute, continuous, "
               "prismatic, fixed)");
        case urdf::Joint::PLANAR:
          fail(jointElement(joint->name),
               "joint type 'planar' is not supported (supported: revolute, continuous, prismatic, "
               "fixed)");
        default:
          fail(jointElement(joint->name),
               "unknown joint type (supported: revolute, continuous, prismatic, fixed)");
      }
    }
  }

  int order(const std::string& joint_name) const {
    auto it = xml_.joint_order.find(joint_name);
    return it == xml_.joint_order.end() ? std::numeric_limits<int>::max() : it->second;
  }

  /// A movable joint must move some mass: otherwise its column of M is zero and M singular.
  void checkSubtreeMasses() const {
    std::vector<double> subtree(model_.nv, 0.0);
    for (int k = model_.nv - 1; k >= 0; --k) {
      subtree[k] += model_.inertia[k].mass;
      if (model_.parent[k] >= 0) subtree[model_.parent[k]] += subtree[k];
    }
    for (int k = 0; k < model_.nv; ++k)
      if (!(subtree[k] > 0.0))
        fail(jointElement(model_.joints[k].name),
             "moves link '" + model_.joints[k].child_link +
                 "' and its subtree, which carry no mass (<inertial> missing or zero): the mass "
                 "matrix would be singular");
  }

  const urdf::ModelInterface& urdf_;
  const XmlIndex& xml_;
  std::string source_;
  Model model_;
  std::vector<InertiaSum> sums_;
  InertiaSum base_sum_;
};

XmlIndex indexXml(const std::string& xml, const std::string& source) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw ModelError(source + ":" + std::to_string(doc.ErrorLineNum()) +
                     ": malformed XML: " + doc.ErrorStr());
  const auto* robot = doc.FirstChildElement("robot");
  if (!robot) throw ModelError(source + ": no <robot> element: not a URDF file");
  XmlIndex index;
  int n = 0;
  for (const auto* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    const char* name = e->Attribute("name");
    if (!name)
      throw ModelError(source + ":" + std::to_string(e->GetLineNum()) +
                       ": <joint>: missing attribute 'name'");
    index.joint_order[name] = n++;
    index.joint_line[name] = e->GetLineNum();
    const char* type = e->Attribute("type");
    if (!type)
      throw ModelError(source + ":" + std::to_string(e->GetLineNum()) + ": <joint name=\"" + name +
                       "\">: missing attribute 'type'");
  }
  for (const auto* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link"))
    if (const char* name = e->Attribute("name")) index.link_line[name] = e->GetLineNum();
  index.numbers = readUrdfNumbers(*robot, source);
  return index;
}

/// The element an urdfdom message is about: urdfdom names joints and links in [brackets] or
/// 'quotes' but gives no line. A named joint is preferred (in "parent link [a] of joint [j]
/// not found" the joint is what is wrong), then a named link. Returns "<line>: <element>" or
/// "" when the message names neither.
std::string locateUrdfdomMessage(const std::string& message, const XmlIndex& index) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < message.size(); ++i) {
    const char open = message[i];
    if (open != '[' && open != '\'') continue;
    const char close = open == '[' ? ']' : '\'';
    const std::size_t end = message.find(close, i + 1);
    if (end == std::string::npos) break;
    names.push_back(message.substr(i + 1, end - i - 1));
    i = end;
  }
  for (const auto& n : names)
    if (auto it = index.joint_line.find(n); it != index.joint_line.end())
      return std::to_string(it->second) + ": <joint name=\"" + n + "\">";
  for (const auto& n : names)
    if (auto it = index.link_line.find(n); it != index.link_line.end())
      return std::to_string(it->second) + ": <link name=\"" + n + "\">";
  return "";
}

/// Model::id of a Model loaded from \p xml: FNV-1a 64 of the text, top bit set (the ids of
/// newModelId count up from 1 and never reach it).
std::uint64_t urdfTextId(const std::string& xml) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : xml) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h | (1ull << 63);
}

}  // namespace

Model loadUrdfString(const std::string& xml, const std::string& source_name) {
  const XmlIndex index = indexXml(xml, source_name);
  urdf::ModelInterfaceSharedPtr urdf;
  std::vector<std::string> messages;
  {
    std::lock_guard<std::mutex> lock(g_console_mutex);
    CapturingHandler handler;
    console_bridge::useOutputHandler(&handler);
    urdf = urdf::parseURDF(xml);
    console_bridge::restorePreviousOutputHandler();
    messages = std::move(handler.messages);
  }
  if (!urdf) {
    // Located at the first message that names a joint or a link; every message is kept.
    std::string where, reasons;
    for (const auto& m : messages) {
      if (where.empty()) where = locateUrdfdomMessage(m, index);
      reasons += "; " + m;
    }
    throw ModelError(source_name + (where.empty() ? std::string(": ") : ":" + where + ": ") +
                     "not a valid URDF (urdfdom)" +
                     (reasons.empty() ? std::string() : ": " + reasons.substr(2)));
  }
  Model model = Builder(*urdf, index, source_name).build();
  model.id = urdfTextId(xml);
  return model;
}

Model loadUrdfFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path + ": cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return loadUrdfString(text.str(), path);
}

}  // namespace tauguard::model
