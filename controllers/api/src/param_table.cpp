// The parameter table: reading, checking, and reasons for refusals.
#include "param_table.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <set>

namespace legd::controller::detail {
namespace {

constexpr std::uint32_t kMaxParams = 4096;

template <std::size_t N>
bool terminated(const char (&s)[N]) {
  return std::memchr(s, '\0', N) != nullptr;
}

}  // namespace

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), value);
  return std::string(buf, r.ptr);
}

std::vector<ParamInfo> read_param_table(const legd_controller_api& api, const void* self) {
  const std::uint32_t count = api.param_count(self);
  if (count > kMaxParams) {
    throw PluginError(std::to_string(count) + " parameters (at most " + std::to_string(kMaxParams) +
                      ")");
  }
  std::vector<ParamInfo> params;
  params.reserve(count);
  std::set<std::string, std::less<>> names;
  for (std::uint32_t i = 0; i < count; ++i) {
    legd_param_desc d;
    std::memset(&d, 0, sizeof(d));
    const Status status = api.param_describe(self, i, &d);
    const std::string at = "parameter " + std::to_string(i);
    if (status != LEGD_STATUS_OK) {
      throw PluginError(at + ": param_describe failed (" + std::string(status_name(status)) + ")");
    }
    if (!terminated(d.name) || !terminated(d.unit) || !terminated(d.description)) {
      throw PluginError(at + ": a string field is not NUL-terminated");
    }
    ParamInfo p;
    p.index = i;
    p.name = d.name;
    p.unit = d.unit;
    p.description = d.description;
    p.min = d.min;
    p.max = d.max;
    p.default_value = d.default_value;
    p.flags = d.flags;
    if (p.name.empty()) throw PluginError(at + ": empty name");
    if (!names.insert(p.name).second) throw PluginError(at + ": duplicate name '" + p.name + "'");
    if (!std::isfinite(p.min) || !std::isfinite(p.max) || !(p.min <= p.max)) {
      throw PluginError(p.name + ": range [" + format_number(p.min) + ", " + format_number(p.max) +
                        "] is not a finite interval");
    }
    if ((p.flags & LEGD_PARAM_BOOLEAN) != 0 && (p.min != 0.0 || p.max != 1.0)) {
      throw PluginError(p.name + ": a boolean parameter must have the range [0, 1]");
    }
    ParamInfo writable = p;
    writable.flags &= ~LEGD_PARAM_READ_ONLY;  // the default must be a value it could take
    if (check_param_value(writable, p.default_value) != LEGD_STATUS_OK) {
      throw PluginError("default value of " +
                        refusal_reason(writable, p.default_value, LEGD_STATUS_OUT_OF_RANGE));
    }
    params.push_back(std::move(p));
  }
  return params;
}

Status check_param_value(const ParamInfo& p, double value) noexcept {
  if ((p.flags & LEGD_PARAM_READ_ONLY) != 0) return LEGD_STATUS_READ_ONLY;
  if (!std::isfinite(value) || value < p.min || value > p.max) return LEGD_STATUS_OUT_OF_RANGE;
  if ((p.flags & (LEGD_PARAM_INTEGER | LEGD_PARAM_BOOLEAN)) != 0 && std::floor(value) != value) {
    return LEGD_STATUS_OUT_OF_RANGE;
  }
  return LEGD_STATUS_OK;
}

std::string refusal_reason(const ParamInfo& p, double value, Status status) {
  if (status == LEGD_STATUS_READ_ONLY) return p.name + ": read-only";
  const std::string v = format_number(value);
  const std::string unit = p.unit.empty() ? "" : " " + p.unit;
  if (!std::isfinite(value)) return p.name + ": " + v + " is not a finite number";
  if (value < p.min || value > p.max) {
    return p.name + ": " + v + " is out of range [" + format_number(p.min) + ", " +
           format_number(p.max) + "]" + unit;
  }
  if ((p.flags & LEGD_PARAM_BOOLEAN) != 0) return p.name + ": " + v + " is not 0 or 1";
  if ((p.flags & LEGD_PARAM_INTEGER) != 0) return p.name + ": " + v + " is not an integer";
  return p.name + ": " + v + " refused";
}

std::string unknown_param_reason(std::span<const ParamInfo> params, std::string_view name) {
  std::string reason = "unknown parameter '" + std::string(name) + "'";
  if (params.empty()) return reason + " (no parameters: not configured?)";
  reason += " (parameters:";
  for (std::size_t i = 0; i < params.size(); ++i) reason += (i == 0 ? " " : ", ") + params[i].name;
  return reason + ")";
}

}  // namespace legd::controller::detail
