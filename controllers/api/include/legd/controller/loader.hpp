#pragma once
// legd::controller_loader: loads controller plugins (plugin_api.h) and drives their
// lifecycle. Used by the daemon and by the in-process simulator alike.
//
//   auto plugin = legd::controller::ControllerPlugin::load("liblegd_impedance_qp.so");
//   legd::controller::ControllerInstance controller(plugin);
//   controller.configure("controllers/impedance_qp.yaml", robot_info);   // may throw
//   controller.activate(state);                                          // RT thread
//   if (controller.update(state, output) != LEGD_STATUS_OK) { /* safe state */ }
//   controller.deactivate();
//
// Each function says whether it is real-time safe. "Real-time safe" functions never
// allocate, lock, log, throw or make a system call (the clock read of update is a vDSO
// call); all others may allocate and throw PluginError.
//
// Threads: a ControllerInstance is not thread-safe. Everything that calls into the plugin
// (activate, update, deactivate, get_param, set_param) must come from one thread at a
// time, in practice the real-time thread at a tick boundary. The parameter *table*
// (params(), find_param(), check_param()) is immutable after configure and may be read
// from any thread, e.g. the LCM thread validating a request before queuing it.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "legd/controller/plugin_api.h"

namespace legd::controller {

/// A LEGD_STATUS_* value.
using Status = std::int32_t;

/// A host-side status, never a plugin's: the plugin's function let an exception out
/// through the C ABI (a C++ plugin with a table of its own; LEGD_DEFINE_CONTROLLER_PLUGIN's
/// functions are noexcept). The loader catches it, and the call's output is not to be used.
inline constexpr Status kStatusThrew = 100;

/// Name of a LEGD_STATUS_* value, e.g. "BAD_STATE", or "THREW" ("UNKNOWN" otherwise). Real-time safe.
const char* status_name(Status status) noexcept;

/// Load or configuration failure; the message names the plugin (file and/or name) and
/// the reason.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A loaded plugin file whose entry point and table passed every check. Shared by the
/// instances made from it, which keep it loaded.
class ControllerPlugin {
 public:
  /// dlopen(path, RTLD_NOW | RTLD_LOCAL) (a path without '/' is searched by dlopen), find
  /// legd_controller_entry, and check the table: ABI version, every struct size, name and
  /// version strings, no null function pointer. Throws PluginError naming the file and
  /// the mismatch. Not real-time safe.
  static std::shared_ptr<const ControllerPlugin> load(const std::filesystem::path& path);

  ~ControllerPlugin();  ///< dlclose. Not real-time safe.
  ControllerPlugin(const ControllerPlugin&) = delete;
  ControllerPlugin& operator=(const ControllerPlugin&) = delete;

  /// The path as given to load.
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  /// The plugin's name and version strings.
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] const std::string& version() const noexcept { return version_; }
  /// The checked table.
  [[nodiscard]] const legd_controller_api& api() const noexcept { return *api_; }

 private:
  ControllerPlugin(std::filesystem::path path, void* handle, const legd_controller_api* api);

  std::filesystem::path path_;
  void* handle_;
  const legd_controller_api* api_;
  std::string name_;
  std::string version_;
};

/// Lifecycle state of an instance.
enum class Lifecycle {
  kCreated,     ///< create done; only configure (once) is allowed
  kConfigured,  ///< configure succeeded (or deactivate); activate or destroy
  kActive,      ///< activate succeeded; update, deactivate
  kFailed,      ///< configure failed; only destruction is left
};

/// Name of a state, e.g. "configured". Real-time safe.
const char* lifecycle_name(Lifecycle state) noexcept;

/// A parameter as the plugin described it, in its own index order.
struct ParamInfo {
  std::uint32_t index = 0;
  std::string name;
  std::string unit;
  std::string description;
  double min = 0.0;
  double max = 0.0;
  double default_value = 0.0;
  std::uint32_t flags = 0;  ///< LEGD_PARAM_*
};

/// Result of a parameter request by name: ok, or a status and a reason for the operator
/// (e.g. "kp: 5000 is out of range [0, 500] Nm/rad").
struct ParamResult {
  Status status = LEGD_STATUS_OK;
  std::string reason;       ///< empty when ok
  std::uint32_t index = 0;  ///< the parameter's index when it was found
  double value = 0.0;       ///< get: the value read; set/check: the value accepted
  [[nodiscard]] bool ok() const noexcept { return status == LEGD_STATUS_OK; }
};

/// One plugin instance: create in the constructor, destroy in the destructor, and the
/// lifecycle in between, enforced. Not copyable or movable (the daemon holds it by
/// unique_ptr and swaps pointers at a tick boundary).
class ControllerInstance {
 public:
  /// Calls create. Throws PluginError if it returns null. Not real-time safe.
  explicit ControllerInstance(std::shared_ptr<const ControllerPlugin> plugin);
  /// Deactivates if active, then calls destroy. Not real-time safe.
  ~ControllerInstance();
  ControllerInstance(const ControllerInstance&) = delete;
  ControllerInstance& operator=(const ControllerInstance&) = delete;

  /// Calls configure once, then reads and checks the parameter table (names unique and
  /// non-empty, min <= default <= max, all finite). Throws PluginError with the plugin's
  /// name and message ("controller 'joint_pd' (<so>): configure('<yaml>') failed
  /// (CONFIG_ERROR): <yaml>:1:5: kp: ...") on failure, after which the instance is
  /// kFailed; also throws when called in any
  /// state but kCreated, or when info.joint_count is 0 or above LEGD_MAX_JOINTS.
  /// config_yaml may be empty (the plugin then receives ""). Not real-time safe.
  void configure(const std::filesystem::path& config_yaml, const legd_robot_info& info);

  /// kConfigured -> kActive. LEGD_STATUS_BAD_STATE in any other state; the plugin's
  /// status if it refuses (state unchanged). Real-time safe.
  Status activate(const legd_robot_state& state) noexcept;

  /// One tick. Zeroes `out` and sets out.joint_count, then (only when kActive and
  /// state.joint_count matches the configured count) calls the plugin and writes
  /// out.status.host_update_time_us. Returns the plugin's status, LEGD_STATUS_BAD_STATE
  /// when not active, LEGD_STATUS_INVALID_ARGUMENT on a joint count mismatch. A non-OK
  /// result means `out` must not be applied. Never throws. Real-time safe.
  Status update(const legd_robot_state& state, legd_controller_output& out) noexcept;

  /// kActive -> kConfigured. LEGD_STATUS_BAD_STATE when not active. The instance is
  /// kConfigured afterwards even if the plugin reports an error. Real-time safe.
  Status deactivate() noexcept;

  [[nodiscard]] Lifecycle state() const noexcept { return state_; }
  [[nodiscard]] const ControllerPlugin& plugin() const noexcept { return *plugin_; }

  // ---- Parameters (the table exists from a successful configure on) ----

  /// The parameter table (empty before configure). Any thread; real-time safe.
  [[nodiscard]] std::span<const ParamInfo> params() const noexcept { return params_; }
  /// Index of a parameter by name. Any thread; real-time safe.
  [[nodiscard]] std::optional<std::uint32_t> find_param(std::string_view name) const noexcept;
  /// Validates a change without applying it: known name, not read-only, finite, in
  /// [min, max], integral/boolean when flagged. Any thread (reads the immutable table
  /// only), e.g. the LCM thread before it queues (index, value) for the RT thread. Not
  /// real-time safe (builds the reason string).
  [[nodiscard]] ParamResult check_param(std::string_view name, double value) const;
  /// Applies a change by index: the same checks as check_param, then the plugin's
  /// param_set. Allowed when kConfigured or kActive (else LEGD_STATUS_BAD_STATE). Call at a
  /// tick boundary, on the thread that calls update. Real-time safe.
  Status set_param(std::uint32_t index, double value) noexcept;
  /// Reads a value by index (kConfigured or kActive). Same thread as update. Real-time safe.
  Status get_param(std::uint32_t index, double& value) const noexcept;
  /// check_param + set_param(index, ...), with the reason on failure. Same thread as
  /// update. Not real-time safe.
  ParamResult set_param(std::string_view name, double value);
  /// get_param by name, with the reason on failure. Same thread as update. Not real-time
  /// safe.
  [[nodiscard]] ParamResult get_param(std::string_view name) const;

 private:
  [[nodiscard]] Status check_value(const ParamInfo& p, double value) const noexcept;
  [[nodiscard]] std::string label() const;

  std::shared_ptr<const ControllerPlugin> plugin_;
  const legd_controller_api* api_;
  void* self_;
  Lifecycle state_ = Lifecycle::kCreated;
  std::uint32_t joint_count_ = 0;
  std::vector<ParamInfo> params_;
};

/// Builds a legd_robot_info from host data (the URDF path made absolute). Throws PluginError if
/// there are more than LEGD_MAX_JOINTS joints, the spans' sizes differ, or a name or the path does
/// not fit. Not real-time safe.
legd_robot_info make_robot_info(const std::filesystem::path& urdf_path,
                                std::span<const std::string> joint_names,
                                std::span<const double> torque_limit,
                                std::span<const double> velocity_limit,
                                std::span<const double> position_lower,
                                std::span<const double> position_upper, double period);

/// load + construct + configure in one step. Not real-time safe; throws PluginError.
std::unique_ptr<ControllerInstance> make_controller(const std::filesystem::path& plugin_path,
                                                    const std::filesystem::path& config_yaml,
                                                    const legd_robot_info& info);

}  // namespace legd::controller
