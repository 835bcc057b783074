#pragma once
// Reading and checking a plugin's parameter table, and the reasons given for refusals.
// Private to the loader.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "legd/controller/loader.hpp"

namespace legd::controller::detail {

/// Reads every descriptor and checks the table: at most 4096 entries, NUL-terminated
/// strings, unique non-empty names, finite min <= default <= max, boolean ranges [0, 1],
/// defaults that pass check_param_value. Throws PluginError. Not real-time safe.
std::vector<ParamInfo> read_param_table(const legd_controller_api& api, const void* self);

/// Whether `value` may be set: LEGD_STATUS_OK, READ_ONLY or OUT_OF_RANGE. Real-time safe.
Status check_param_value(const ParamInfo& p, double value) noexcept;

/// The operator-facing reason for a refusal by check_param_value, e.g.
/// "kp: 5000 is out of range [0, 500] Nm/rad". Not real-time safe.
std::string refusal_reason(const ParamInfo& p, double value, Status status);

/// "unknown parameter 'x' (parameters: kp, kd)". Not real-time safe.
std::string unknown_param_reason(std::span<const ParamInfo> params, std::string_view name);

/// Shortest round-trip decimal form of a double ("0.1", "5000", "nan"). Not real-time safe.
std::string format_number(double value);

}  // namespace legd::controller::detail
