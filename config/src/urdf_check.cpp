#include "urdf_check.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <fstream>
#include <iterator>
#include <system_error>

namespace legd::config::detail {
namespace {

// Collects urdfdom's error and warning messages (console_bridge) while parsing, so they
// go into the ConfigError instead of only onto stderr. Installed for one parse call.
class CaptureLog : public console_bridge::OutputHandler {
 public:
  CaptureLog() { console_bridge::useOutputHandler(this); }
  ~CaptureLog() override { console_bridge::restorePreviousOutputHandler(); }
  CaptureLog(const CaptureLog&) = delete;
  CaptureLog& operator=(const CaptureLog&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      text_ += (text_.empty() ? "" : "; ") + text;
    }
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

std::string type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

}  // namespace

UrdfFacts read_urdf(const std::filesystem::path& urdf, const Value& where) {
  const std::string name = "URDF '" + urdf.string() + "'";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(urdf, ec)) {
    where.fail("cannot load " + name + ": no such file");
  }
  std::ifstream in(urdf, std::ios::binary);
  std::string xml{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (!in && !in.eof()) {
    where.fail("cannot load " + name + ": cannot read the file");
  }

  urdf::ModelInterfaceSharedPtr model;
  std::string log;
  {
    CaptureLog capture;
    model = urdf::parseURDF(xml);
    log = capture.text();
  }
  if (!model) {
    where.fail("cannot load " + name + ": " +
               (log.empty() ? std::string("urdfdom rejected it") : log));
  }

  UrdfFacts facts;
  facts.robot_name = model->getName();
  for (const auto& [joint_name, joint] : model->joints_) {
    UrdfJoint j;
    j.type = type_name(joint->type);
    j.movable = joint->type != urdf::Joint::FIXED && joint->type != urdf::Joint::UNKNOWN;
    if (joint->limits) {
      j.has_limits = true;
      j.lower = joint->limits->lower;
      j.upper = joint->limits->upper;
      j.effort = joint->limits->effort;
      j.velocity = joint->limits->velocity;
    }
    facts.joints.emplace(joint_name, j);
  }
  return facts;
}

}  // namespace legd::config::detail
