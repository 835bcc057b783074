// URDF -> Model. urdfdom parses; tinyxml (urdfdom's own XML library) is used only for the
// facts urdfdom's DOM forgets: whether an <axis> was written, and the document order of joints.
#include "legd/dynamics/urdf.hpp"

#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <console_bridge/console.h>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "legd/dynamics/builder.hpp"

namespace legd::dynamics {

namespace {

// Collects urdfdom's console_bridge messages so they can go into the exception text.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*file*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw UrdfError("URDF " + source + ": " + what);
}

Transform to_transform(const urdf::Pose& pose) {
  Transform X;
  double x = 0, y = 0, z = 0, w = 1;
  pose.rotation.getQuaternion(x, y, z, w);
  X.R = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.p = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

LinkInertia to_inertia(const urdf::Inertial& in) {
  const Transform X = to_transform(in.origin);
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  LinkInertia r;
  r.mass = in.mass;
  r.com = X.p;
  r.I_com = X.R * I * X.R.transpose();  // URDF gives it in the <inertial><origin> frame
  return r;
}

struct XmlFacts {
  std::map<std::string, int> joint_order;  // name -> position in the file
};

// Structural checks on the raw XML, before urdfdom (which would either fail with a generic
// message or, for a missing axis, silently use 1 0 0).
XmlFacts check_xml(const std::string& xml, const std::string& source) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) fail(source, std::string("not well-formed XML: ") + doc.ErrorDesc());
  const TiXmlElement* robot = doc.RootElement();
  if (robot == nullptr || std::string(robot->Value()) != "robot") fail(source, "no <robot> element");
  XmlFacts facts;
  std::set<std::string> links, children;
  for (const TiXmlElement* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
    const char* name = e->Attribute("name");
    if (name == nullptr) fail(source, "a <link> has no name");
    links.insert(name);
  }
  int index = 0;
  static const std::set<std::string> kSupported = {"revolute", "continuous", "fixed"};
  static const std::set<std::string> kKnownUnsupported = {"prismatic", "planar", "floating"};
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    const char* name_c = e->Attribute("name");
    const std::string name = name_c ? name_c : "";
    if (name.empty()) fail(source, "a <joint> has no name");
    const char* type_c = e->Attribute("type");
    const std::string type = type_c ? type_c : "";
    if (kSupported.count(type) == 0) {
      if (kKnownUnsupported.count(type) != 0) {
        fail(source, "joint '" + name + "' has type '" + type +
                         "', which legd::dynamics does not support (revolute, continuous, fixed)");
      }
      fail(source, "joint '" + name + "' has unknown type '" + type +
                       "' (URDF knows revolute, continuous, prismatic, fixed, floating, planar)");
    }
    if (type != "fixed") {
      const TiXmlElement* axis = e->FirstChildElement("axis");
      if (axis == nullptr || axis->Attribute("xyz") == nullptr) {
        fail(source, "joint '" + name + "' (" + type +
                         ") has no <axis xyz=\"...\"/>; state the axis explicitly");
      }
    }
    const TiXmlElement* child = e->FirstChildElement("child");
    const TiXmlElement* parent = e->FirstChildElement("parent");
    const char* cl = child ? child->Attribute("link") : nullptr;
    const char* pl = parent ? parent->Attribute("link") : nullptr;
    if (cl == nullptr || pl == nullptr) fail(source, "joint '" + name + "' lacks <parent link> or <child link>");
    if (links.count(cl) == 0) fail(source, "joint '" + name + "' names child link '" + cl + "', which does not exist");
    if (links.count(pl) == 0) fail(source, "joint '" + name + "' names parent link '" + pl + "', which does not exist");
    if (!children.insert(cl).second) fail(source, "link '" + std::string(cl) + "' is the child of two joints");
    facts.joint_order[name] = index++;
  }
  std::vector<std::string> roots;
  for (const auto& l : links) {
    if (children.count(l) == 0) roots.push_back(l);
  }
  if (roots.size() != 1) {
    std::string list;
    for (const auto& r : roots) list += (list.empty() ? "'" : ", '") + r + "'";
    fail(source, "links do not form one tree: " + std::to_string(roots.size()) +
                     " links have no parent joint (" + list +
                     "); every link but the root must be connected by a joint");
  }
  return facts;
}

}  // namespace

Model model_from_urdf_string(const std::string& xml, const UrdfOptions& options,
                             const std::string& source) {
  const XmlFacts facts = check_xml(xml, source);

  CaptureHandler capture;
  console_bridge::useOutputHandler(&capture);
  const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(xml);
  console_bridge::restorePreviousOutputHandler();
  if (!urdf_model) fail(source, "urdfdom could not parse it: " + capture.messages);

  const urdf::LinkConstSharedPtr root = urdf_model->getRoot();
  if (!root) fail(source, "no root link");
  std::optional<LinkInertia> root_inertia;
  if (root->inertial) root_inertia = to_inertia(*root->inertial);
  try {
    ModelBuilder builder(root->name, options.floating_base, root_inertia);
    // Depth-first pre-order with an explicit stack of joints; siblings in file order.
    const auto sorted_children = [&](const urdf::LinkConstSharedPtr& link) {
      std::vector<urdf::JointSharedPtr> joints = link->child_joints;
      std::sort(joints.begin(), joints.end(), [&](const auto& a, const auto& b) {
        return facts.joint_order.at(a->name) > facts.joint_order.at(b->name);  // reversed
      });
      return joints;
    };
    std::vector<urdf::JointSharedPtr> stack = sorted_children(root);
    while (!stack.empty()) {
      const urdf::JointSharedPtr j = stack.back();
      stack.pop_back();
      const urdf::LinkConstSharedPtr child = urdf_model->getLink(j->child_link_name);
      const Transform X_PJ = to_transform(j->parent_to_joint_origin_transform);
      if (j->type == urdf::Joint::FIXED) {
        std::optional<LinkInertia> in;
        if (child->inertial) in = to_inertia(*child->inertial);
        builder.add_fixed(j->name, j->parent_link_name, child->name, X_PJ, in);
      } else {
        const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
        if (!(axis.norm() > 1e-12)) fail(source, "joint '" + j->name + "' has a zero <axis>");
        // A link without <inertial> may still get mass from links fixed to it; build()
        // refuses a moving body that ends up with none.
        builder.add_revolute(j->name, j->parent_link_name, child->name, X_PJ, axis,
                             child->inertial ? to_inertia(*child->inertial) : LinkInertia{});
      }
      for (const auto& cj : sorted_children(child)) stack.push_back(cj);
    }
    return builder.build();
  } catch (const std::invalid_argument& e) {
    fail(source, e.what());
  }
}

Model model_from_urdf_file(const std::string& path, const UrdfOptions& options) {
  std::ifstream in(path);
  if (!in) throw UrdfError("URDF " + path + ": cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return model_from_urdf_string(ss.str(), options, path);
}

}  // namespace legd::dynamics
