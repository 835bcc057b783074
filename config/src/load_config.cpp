#include "legd/config/config.hpp"
#include "legd/config/yaml_reader.hpp"
#include "sections.hpp"

#include <algorithm>

namespace legd::config {

std::optional<std::size_t> Config::joint_index(std::string_view name) const {
  const auto it = std::find(robot.joint_order.begin(), robot.joint_order.end(), name);
  if (it == robot.joint_order.end()) {
    return std::nullopt;
  }
  return static_cast<std::size_t>(it - robot.joint_order.begin());
}

Config load_config(const std::filesystem::path& file) {
  const Value root = parse_yaml_file(file);
  const std::filesystem::path dir = file.parent_path();
  using namespace detail;  // the section readers, sections.hpp
  Config cfg;
  cfg.file = file;
  Sources src;
  std::optional<Value> urdf_key;
  std::optional<Value> daemon_key;

  root.read_map([&](MapReader& m) {
    // Order matters: later sections refer to the joint order, the buses and the period.
    read_robot(m.required("robot"), dir, cfg, src, urdf_key);
    read_loop(m.required("loop"), cfg.loop);
    read_can(m.required("can"), cfg);
    read_drives(m.required("drives"), cfg, src);
    read_controller(m.required("controller"), dir, cfg.controller);
    read_gains(m.required("gains"), cfg, cfg.gains);
    read_lcm(m.required("lcm"), cfg.lcm);
    daemon_key = m.required("daemon");  // read after the URDF check: it needs the final joints
    if (auto e = m.optional("estimator")) read_estimator(*e, cfg.estimator);
    cfg.logging.level = "info";
    if (auto logging = m.optional("logging")) {
      logging->read_map([&](MapReader& l) {
        cfg.logging.level = l.required("level").as_choice(
            {"trace", "debug", "info", "warn", "error", "critical", "off"});
      });
    }
  });
  check_urdf(*urdf_key, cfg, src);
  read_daemon(*daemon_key, cfg, cfg.daemon);
  return cfg;
}

}  // namespace legd::config
