#pragma once
// Helpers for writing a controller plugin in C++: the C table of plugin_api.h built from
// a class, with exceptions caught at the boundary and parameter requests checked against
// the class's own descriptors before they reach it.
//
//   class MyController {
//    public:
//     void configure(std::string_view yaml_path, const legd_robot_info& info);  // may throw
//     legd::controller::Status activate(const legd_robot_state& state) noexcept;
//     legd::controller::Status update(const legd_robot_state& state,
//                                     legd_controller_output& out) noexcept;
//     legd::controller::Status deactivate() noexcept;
//     std::span<const legd_param_desc> params() const noexcept;   // fixed after configure
//     legd::controller::Status param_get(std::uint32_t index, double& value) const noexcept;
//     legd::controller::Status param_set(std::uint32_t index, double value) noexcept;
//   };
//   LEGD_DEFINE_CONTROLLER_PLUGIN(MyController, "my_controller", "0.1.0")
//
// configure reports a bad config by throwing (std::exception): its what() becomes the
// host's error text, so make it "<file>:<line>:<col>: <key>: <reason>". The real-time
// functions are noexcept: an exception there terminates the process, as it should.
// param_set is only called with an index < params().size() and a value that passed the
// descriptor's range, integer, boolean and read-only checks.
//
// This header is for plugins; hosts use loader.hpp.

#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <new>
#include <span>
#include <string_view>

#include "legd/controller/envelope.hpp"
#include "legd/controller/plugin_api.h"

namespace legd::controller {

using Status = std::int32_t;

/// Copies `message` into a configure error buffer, truncated, NUL-terminated. Real-time safe.
inline void write_error(char* buf, std::size_t len, std::string_view message) noexcept {
  if (buf == nullptr || len == 0) return;
  const std::size_t n = message.size() < len - 1 ? message.size() : len - 1;
  std::memcpy(buf, message.data(), n);
  buf[n] = '\0';
}

/// A parameter descriptor; strings longer than their field are truncated. Real-time safe.
constexpr legd_param_desc make_param_desc(std::string_view name, std::string_view unit,
                                          std::string_view description, double min, double max,
                                          double default_value, std::uint32_t flags = 0) noexcept {
  legd_param_desc d{};
  const auto copy = [](char* dst, std::size_t cap, std::string_view src) {
    const std::size_t n = src.size() < cap - 1 ? src.size() : cap - 1;
    for (std::size_t i = 0; i < n; ++i) dst[i] = src[i];
    dst[n] = '\0';
  };
  copy(d.name, sizeof(d.name), name);
  copy(d.unit, sizeof(d.unit), unit);
  copy(d.description, sizeof(d.description), description);
  d.min = min;
  d.max = max;
  d.default_value = default_value;
  d.flags = flags;
  return d;
}

/// The four read-only parameters that declare a command envelope (envelope.hpp), in the
/// order vx_forward, vx_backward, vy, yaw_rate. Real-time safe.
constexpr std::array<legd_param_desc, 4> envelope_param_descs(const Envelope& e) noexcept {
  return {make_param_desc("envelope.vx_forward", "m/s", "largest forward speed (read-only)", e.vx_forward,
                          e.vx_forward, e.vx_forward, LEGD_PARAM_READ_ONLY),
          make_param_desc("envelope.vx_backward", "m/s", "largest backward speed, a magnitude (read-only)",
                          e.vx_backward, e.vx_backward, e.vx_backward, LEGD_PARAM_READ_ONLY),
          make_param_desc("envelope.vy", "m/s", "largest lateral speed (read-only)", e.vy, e.vy, e.vy,
                          LEGD_PARAM_READ_ONLY),
          make_param_desc("envelope.yaw_rate", "rad/s", "largest yaw rate (read-only)", e.yaw_rate, e.yaw_rate,
                          e.yaw_rate, LEGD_PARAM_READ_ONLY)};
}

/// Whether `value` satisfies descriptor `d`: LEGD_STATUS_OK, READ_ONLY or OUT_OF_RANGE.
/// Real-time safe.
inline Status check_param(const legd_param_desc& d, double value) noexcept {
  if ((d.flags & LEGD_PARAM_READ_ONLY) != 0) return LEGD_STATUS_READ_ONLY;
  if (!std::isfinite(value) || value < d.min || value > d.max) return LEGD_STATUS_OUT_OF_RANGE;
  if ((d.flags & (LEGD_PARAM_INTEGER | LEGD_PARAM_BOOLEAN)) != 0 && std::floor(value) != value) {
    return LEGD_STATUS_OUT_OF_RANGE;
  }
  return LEGD_STATUS_OK;
}

/// What LEGD_DEFINE_CONTROLLER_PLUGIN needs of a controller class.
template <class T>
concept Controller = std::default_initializable<T> &&
    requires(T t, const T ct, std::string_view path, const legd_robot_info& info,
             const legd_robot_state& state, legd_controller_output& out, std::uint32_t i, double v,
             double& vr) {
  t.configure(path, info);
  { t.activate(state) }
  noexcept->std::same_as<Status>;
  { t.update(state, out) }
  noexcept->std::same_as<Status>;
  { t.deactivate() }
  noexcept->std::same_as<Status>;
  { ct.params() }
  noexcept->std::convertible_to<std::span<const legd_param_desc>>;
  { ct.param_get(i, vr) }
  noexcept->std::same_as<Status>;
  { t.param_set(i, v) }
  noexcept->std::same_as<Status>;
};

/// The C entry points for class T (used by LEGD_DEFINE_CONTROLLER_PLUGIN).
template <Controller T>
struct PluginAdapter {
  static T& as(void* self) noexcept { return *static_cast<T*>(self); }
  static const T& as(const void* self) noexcept { return *static_cast<const T*>(self); }

  static void* create() noexcept { return new (std::nothrow) T(); }

  static std::int32_t configure(void* self, const char* path, const legd_robot_info* info,
                                char* error_buf, std::size_t error_len) noexcept {
    if (self == nullptr || info == nullptr) {
      write_error(error_buf, error_len, "configure: null instance or robot info");
      return LEGD_STATUS_INVALID_ARGUMENT;
    }
    try {
      as(self).configure(path != nullptr ? std::string_view(path) : std::string_view(), *info);
      return LEGD_STATUS_OK;
    } catch (const std::exception& e) {
      write_error(error_buf, error_len, e.what());
    } catch (...) {
      write_error(error_buf, error_len, "configure: unknown exception");
    }
    return LEGD_STATUS_CONFIG_ERROR;
  }

  static std::int32_t activate(void* self, const legd_robot_state* state) noexcept {
    if (self == nullptr || state == nullptr) return LEGD_STATUS_INVALID_ARGUMENT;
    return as(self).activate(*state);
  }

  static std::int32_t update(void* self, const legd_robot_state* state,
                             legd_controller_output* out) noexcept {
    if (self == nullptr || state == nullptr || out == nullptr) return LEGD_STATUS_INVALID_ARGUMENT;
    return as(self).update(*state, *out);
  }

  static std::int32_t deactivate(void* self) noexcept {
    if (self == nullptr) return LEGD_STATUS_INVALID_ARGUMENT;
    return as(self).deactivate();
  }

  static void destroy(void* self) noexcept { delete static_cast<T*>(self); }

  static std::uint32_t param_count(const void* self) noexcept {
    if (self == nullptr) return 0;
    return static_cast<std::uint32_t>(std::span<const legd_param_desc>(as(self).params()).size());
  }

  static std::int32_t param_describe(const void* self, std::uint32_t index,
                                     legd_param_desc* desc) noexcept {
    if (self == nullptr || desc == nullptr) return LEGD_STATUS_INVALID_ARGUMENT;
    const std::span<const legd_param_desc> params = as(self).params();
    if (index >= params.size()) return LEGD_STATUS_INVALID_ARGUMENT;
    *desc = params[index];
    return LEGD_STATUS_OK;
  }

  static std::int32_t param_get(const void* self, std::uint32_t index, double* value) noexcept {
    if (self == nullptr || value == nullptr) return LEGD_STATUS_INVALID_ARGUMENT;
    if (index >= std::span<const legd_param_desc>(as(self).params()).size()) {
      return LEGD_STATUS_INVALID_ARGUMENT;
    }
    return as(self).param_get(index, *value);
  }

  static std::int32_t param_set(void* self, std::uint32_t index, double value) noexcept {
    if (self == nullptr) return LEGD_STATUS_INVALID_ARGUMENT;
    const std::span<const legd_param_desc> params = as(self).params();
    if (index >= params.size()) return LEGD_STATUS_INVALID_ARGUMENT;
    const Status checked = check_param(params[index], value);
    if (checked != LEGD_STATUS_OK) return checked;
    return as(self).param_set(index, value);
  }
};

/// The table for class T, with this build's ABI version and struct sizes.
template <Controller T>
constexpr legd_controller_api make_plugin_api(const char* name, const char* version) noexcept {
  using A = PluginAdapter<T>;
  legd_controller_api api{};
  api.abi_version = LEGD_CONTROLLER_ABI_VERSION;
  api.sizeof_api = sizeof(legd_controller_api);
  api.sizeof_robot_info = sizeof(legd_robot_info);
  api.sizeof_robot_state = sizeof(legd_robot_state);
  api.sizeof_controller_output = sizeof(legd_controller_output);
  api.sizeof_param_desc = sizeof(legd_param_desc);
  api.name = name;
  api.version = version;
  api.create = &A::create;
  api.configure = &A::configure;
  api.activate = &A::activate;
  api.update = &A::update;
  api.deactivate = &A::deactivate;
  api.destroy = &A::destroy;
  api.param_count = &A::param_count;
  api.param_describe = &A::param_describe;
  api.param_get = &A::param_get;
  api.param_set = &A::param_set;
  return api;
}

}  // namespace legd::controller

/// Defines the plugin's entry point for controller class `Type` (at namespace scope, in
/// exactly one source file of the plugin).
#define LEGD_DEFINE_CONTROLLER_PLUGIN(Type, name_literal, version_literal)               \
  extern "C" LEGD_PLUGIN_EXPORT const legd_controller_api* legd_controller_entry(void) { \
    static constexpr legd_controller_api api =                                           \
        ::legd::controller::make_plugin_api<Type>(name_literal, version_literal);        \
    return &api;                                                                         \
  }
