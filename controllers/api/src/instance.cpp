// ControllerInstance: the lifecycle state machine around one plugin instance.
#include <chrono>
#include <cstring>
#include <string>

#include "legd/controller/loader.hpp"
#include "param_table.hpp"

namespace legd::controller {

const char* status_name(Status status) noexcept {
  switch (status) {
    case LEGD_STATUS_OK:
      return "OK";
    case LEGD_STATUS_INVALID_ARGUMENT:
      return "INVALID_ARGUMENT";
    case LEGD_STATUS_OUT_OF_RANGE:
      return "OUT_OF_RANGE";
    case LEGD_STATUS_BAD_STATE:
      return "BAD_STATE";
    case LEGD_STATUS_CONFIG_ERROR:
      return "CONFIG_ERROR";
    case LEGD_STATUS_BAD_INPUT:
      return "BAD_INPUT";
    case LEGD_STATUS_FAILED:
      return "FAILED";
    case LEGD_STATUS_READ_ONLY:
      return "READ_ONLY";
    case LEGD_STATUS_INTERNAL:
      return "INTERNAL";
    case kStatusThrew:
      return "THREW";
    default:
      return "UNKNOWN";
  }
}

const char* lifecycle_name(Lifecycle state) noexcept {
  switch (state) {
    case Lifecycle::kCreated:
      return "created";
    case Lifecycle::kConfigured:
      return "configured";
    case Lifecycle::kActive:
      return "active";
    case Lifecycle::kFailed:
      return "failed";
  }
  return "unknown";
}

ControllerInstance::ControllerInstance(std::shared_ptr<const ControllerPlugin> plugin)
    : plugin_(std::move(plugin)), api_(nullptr), self_(nullptr) {
  if (!plugin_) throw PluginError("ControllerInstance: no plugin");
  api_ = &plugin_->api();
  self_ = api_->create();
  if (self_ == nullptr) throw PluginError(label() + ": create() returned null");
}

ControllerInstance::~ControllerInstance() {
  if (state_ == Lifecycle::kActive) (void)deactivate();
  api_->destroy(self_);
}

std::string ControllerInstance::label() const {
  return "controller '" + plugin_->name() + "' (" + plugin_->path().string() + ")";
}

void ControllerInstance::configure(const std::filesystem::path& config_yaml,
                                   const legd_robot_info& info) {
  if (state_ != Lifecycle::kCreated) {
    throw PluginError(label() + ": configure called while " + lifecycle_name(state_) +
                      "; configure is allowed once, on a newly created instance");
  }
  if (info.joint_count == 0 || info.joint_count > LEGD_MAX_JOINTS) {
    throw PluginError(label() + ": robot info has " + std::to_string(info.joint_count) +
                      " joints; 1 to " + std::to_string(LEGD_MAX_JOINTS) + " are supported");
  }
  const std::string yaml = config_yaml.string();
  std::string error(4096, '\0');
  const Status status = api_->configure(self_, yaml.c_str(), &info, error.data(), error.size());
  error.back() = '\0';
  error.resize(std::strlen(error.c_str()));
  if (status != LEGD_STATUS_OK) {
    state_ = Lifecycle::kFailed;
    throw PluginError(label() + ": configure(" +
                      (yaml.empty() ? "no config file" : "'" + yaml + "'") + ") failed (" +
                      status_name(status) +
                      "): " + (error.empty() ? "the plugin gave no reason" : error));
  }
  try {
    params_ = detail::read_param_table(*api_, self_);
  } catch (const PluginError& e) {
    state_ = Lifecycle::kFailed;
    throw PluginError(label() + ": bad parameter table: " + e.what());
  }
  joint_count_ = info.joint_count;
  state_ = Lifecycle::kConfigured;
}

Status ControllerInstance::activate(const legd_robot_state& state) noexcept {
  if (state_ != Lifecycle::kConfigured) return LEGD_STATUS_BAD_STATE;
  if (state.joint_count != joint_count_) return LEGD_STATUS_INVALID_ARGUMENT;
  Status status = kStatusThrew;
  try {
    status = api_->activate(self_, &state);
  } catch (...) {  // an exception that crossed the C ABI: the plugin's fault, not ours
  }
  if (status == LEGD_STATUS_OK) state_ = Lifecycle::kActive;
  return status;
}

Status ControllerInstance::update(const legd_robot_state& state,
                                  legd_controller_output& out) noexcept {
  // A known starting point whatever happens next: torque mode, zero torque.
  std::memset(&out, 0, sizeof(out));
  out.joint_count = state.joint_count <= LEGD_MAX_JOINTS ? state.joint_count : 0;
  out.status.qp_status = LEGD_QP_NOT_RUN;
  if (state_ != Lifecycle::kActive) return LEGD_STATUS_BAD_STATE;
  if (state.joint_count != joint_count_) return LEGD_STATUS_INVALID_ARGUMENT;

  const auto start = std::chrono::steady_clock::now();  // vDSO clock_gettime
  Status status = kStatusThrew;
  try {
    status = api_->update(self_, &state, &out);
  } catch (...) {  // an exception that crossed the C ABI: `out` is not to be used
  }
  const auto stop = std::chrono::steady_clock::now();
  out.status.host_update_time_us = std::chrono::duration<double, std::micro>(stop - start).count();
  if (status == LEGD_STATUS_OK && out.joint_count != joint_count_) {
    status = LEGD_STATUS_INTERNAL;  // the plugin overwrote the host's count
  }
  return status;
}

Status ControllerInstance::deactivate() noexcept {
  if (state_ != Lifecycle::kActive) return LEGD_STATUS_BAD_STATE;
  Status status = kStatusThrew;
  try {
    status = api_->deactivate(self_);
  } catch (...) {
  }
  state_ = Lifecycle::kConfigured;
  return status;
}

// ---- Parameters ----

std::optional<std::uint32_t> ControllerInstance::find_param(std::string_view name) const noexcept {
  for (const ParamInfo& p : params_) {
    if (p.name == name) return p.index;
  }
  return std::nullopt;
}

Status ControllerInstance::check_value(const ParamInfo& p, double value) const noexcept {
  return detail::check_param_value(p, value);
}

ParamResult ControllerInstance::check_param(std::string_view name, double value) const {
  ParamResult result;
  const std::optional<std::uint32_t> index = find_param(name);
  if (!index) {
    result.status = LEGD_STATUS_INVALID_ARGUMENT;
    result.reason = detail::unknown_param_reason(params_, name);
    return result;
  }
  const ParamInfo& p = params_[*index];
  result.index = *index;
  result.value = value;
  result.status = check_value(p, value);
  if (result.status != LEGD_STATUS_OK)
    result.reason = detail::refusal_reason(p, value, result.status);
  return result;
}

Status ControllerInstance::set_param(std::uint32_t index, double value) noexcept {
  if (state_ != Lifecycle::kConfigured && state_ != Lifecycle::kActive)
    return LEGD_STATUS_BAD_STATE;
  if (index >= params_.size()) return LEGD_STATUS_INVALID_ARGUMENT;
  const Status checked = check_value(params_[index], value);
  if (checked != LEGD_STATUS_OK) return checked;
  try {
    return api_->param_set(self_, index, value);
  } catch (...) {
    return kStatusThrew;
  }
}

Status ControllerInstance::get_param(std::uint32_t index, double& value) const noexcept {
  if (state_ != Lifecycle::kConfigured && state_ != Lifecycle::kActive)
    return LEGD_STATUS_BAD_STATE;
  if (index >= params_.size()) return LEGD_STATUS_INVALID_ARGUMENT;
  try {
    return api_->param_get(self_, index, &value);
  } catch (...) {
    return kStatusThrew;
  }
}

ParamResult ControllerInstance::set_param(std::string_view name, double value) {
  ParamResult result = check_param(name, value);
  if (!result.ok()) return result;
  result.status = set_param(result.index, value);
  if (!result.ok()) {
    result.reason = std::string(name) + ": " + label() + " refused " +
                    detail::format_number(value) + " (" + status_name(result.status) + ")";
  }
  return result;
}

ParamResult ControllerInstance::get_param(std::string_view name) const {
  ParamResult result;
  const std::optional<std::uint32_t> index = find_param(name);
  if (!index) {
    result.status = LEGD_STATUS_INVALID_ARGUMENT;
    result.reason = detail::unknown_param_reason(params_, name);
    return result;
  }
  result.index = *index;
  result.status = get_param(*index, result.value);
  if (!result.ok()) {
    result.reason = std::string(name) + ": cannot read while " + lifecycle_name(state_) + " (" +
                    status_name(result.status) + ")";
  }
  return result;
}

}  // namespace legd::controller
