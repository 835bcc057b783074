// make_robot_info and make_controller: the host-side conveniences.
#include <cstring>
#include <string>

#include "legd/controller/loader.hpp"

namespace legd::controller {
namespace {

template <std::size_t N>
void copy_string(char (&dst)[N], const std::string& src, const std::string& what) {
  if (src.size() >= N) {
    throw PluginError("robot info: " + what + " '" + src + "' is longer than " +
                      std::to_string(N - 1) + " characters");
  }
  std::memcpy(dst, src.c_str(), src.size() + 1);
}

}  // namespace

legd_robot_info make_robot_info(const std::filesystem::path& urdf_path,
                                std::span<const std::string> joint_names,
                                std::span<const double> torque_limit,
                                std::span<const double> velocity_limit,
                                std::span<const double> position_lower,
                                std::span<const double> position_upper, double period) {
  const std::size_t n = joint_names.size();
  if (n == 0 || n > LEGD_MAX_JOINTS) {
    throw PluginError("robot info: " + std::to_string(n) + " joints; 1 to " +
                      std::to_string(LEGD_MAX_JOINTS) + " are supported");
  }
  if (torque_limit.size() != n || velocity_limit.size() != n || position_lower.size() != n ||
      position_upper.size() != n) {
    throw PluginError("robot info: every limit needs one value per joint (" + std::to_string(n) +
                      ")");
  }
  if (!(period > 0.0)) throw PluginError("robot info: period must be positive");
  legd_robot_info info;
  std::memset(&info, 0, sizeof(info));
  const std::filesystem::path urdf =
      urdf_path.empty() ? urdf_path : std::filesystem::absolute(urdf_path);
  copy_string(info.urdf_path, urdf.string(), "URDF path");
  for (std::size_t i = 0; i < n; ++i) {
    copy_string(info.joint_names[i], joint_names[i], "joint name");
    info.torque_limit[i] = torque_limit[i];
    info.velocity_limit[i] = velocity_limit[i];
    info.position_lower[i] = position_lower[i];
    info.position_upper[i] = position_upper[i];
  }
  info.joint_count = static_cast<std::uint32_t>(n);
  info.period = period;
  return info;
}

std::unique_ptr<ControllerInstance> make_controller(const std::filesystem::path& plugin_path,
                                                    const std::filesystem::path& config_yaml,
                                                    const legd_robot_info& info) {
  auto instance = std::make_unique<ControllerInstance>(ControllerPlugin::load(plugin_path));
  instance->configure(config_yaml, info);
  return instance;
}

}  // namespace legd::controller
