#pragma once
// Private to legd::config: the readers of legd.yaml's sections, used by load_config in
// this order: robot, loop, can, drives, controller, gains, lcm; then check_urdf.

#include "legd/config/config.hpp"
#include "legd/config/yaml_reader.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace legd::config::detail {

/// Where the values came from, for messages that point at the right line, where the
/// Config itself does not keep it.
struct Sources {
  std::vector<Value> joint_order;  ///< per joint: its robot.joint_order item
  struct Limits {
    Value torque, velocity, lower, upper;
  };
  std::vector<Limits> limits;  ///< per joint: the drives.* value each limit came from
};

/// A relative path in the YAML file is relative to the file's directory `dir`.
std::filesystem::path resolve(const std::filesystem::path& dir, const std::filesystem::path& p);

/// Fills cfg.robot; `urdf_key` gets the robot.urdf value (for URDF errors).
void read_robot(const Value& v, const std::filesystem::path& dir, Config& cfg, Sources& src,
                std::optional<Value>& urdf_key);
/// Fills cfg.can (needs cfg.robot).
void read_can(const Value& v, Config& cfg);
/// Fills cfg.drives (needs cfg.robot and cfg.loop).
void read_drives(const Value& v, Config& cfg, Sources& src);
void read_loop(const Value& v, LoopConfig& loop);
void read_controller(const Value& v, const std::filesystem::path& dir, ControllerConfig& c);
/// Fills cfg.gains (needs cfg.robot).
void read_gains(const Value& v, const Config& cfg, GainsConfig& g);
void read_lcm(const Value& v, LcmConfig& lcm);
/// Fills cfg.daemon (needs cfg.robot, cfg.loop and cfg.drives).
void read_daemon(const Value& v, const Config& cfg, DaemonConfig& d);
/// Fills cfg.estimator: the known keys, each checked for its range.
void read_estimator(const Value& v, EstimatorConfig& e);
/// Loads the URDF and checks the joint order and the drive limits against it.
void check_urdf(const Value& urdf_key, const Config& cfg, const Sources& src);

}  // namespace legd::config::detail
