// misbehave: a test controller plugin that does, on request, what a broken plugin can do
// to its host. It holds the posture it was activated in (joint impedance, kp 200, kd 5,
// the measured torques as feed-forward) until parameter `mode` says otherwise:
//   mode 0  healthy
//        1  update throws a C++ exception (through the C ABI: this plugin's table is its
//           own, not LEGD_DEFINE_CONTROLLER_PLUGIN's, whose functions are noexcept)
//        2  update dereferences a null pointer (SIGSEGV)
//        3  update never returns (spins)
//        4  update takes `slow_ms` milliseconds (sleeps), then returns its output
// Written against the raw C table so that each misbehaviour reaches the host as a plugin
// built elsewhere would deliver it. No configuration file.
#include <time.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "legd/controller/plugin_api.h"

namespace {

struct Instance {
  std::uint32_t n = 0;
  int mode = 0;
  double slow_ms = 20.0;
  std::array<double, LEGD_MAX_JOINTS> hold{};
  std::array<double, LEGD_MAX_JOINTS> tau{};
};

void* create() { return new Instance(); }
void destroy(void* self) { delete static_cast<Instance*>(self); }

std::int32_t configure(void* self, const char*, const legd_robot_info* info, char*, std::size_t) {
  static_cast<Instance*>(self)->n = info->joint_count;
  return LEGD_STATUS_OK;
}

std::int32_t activate(void* self, const legd_robot_state* s) {
  auto& p = *static_cast<Instance*>(self);
  for (std::uint32_t i = 0; i < p.n; ++i) {
    p.hold[i] = s->q[i];
    p.tau[i] = s->tau[i];
  }
  return LEGD_STATUS_OK;
}

int* volatile g_null = nullptr;

// A real memory fault, which the daemon's containment must catch: not one a sanitizer
// stops first (UBSan's null check aborts the whole process; ASan reports the address).
__attribute__((no_sanitize("address"))) __attribute__((no_sanitize("undefined"))) void segfault() {
  *static_cast<volatile int*>(g_null) = 1;
}

std::int32_t update(void* self, const legd_robot_state*, legd_controller_output* out) {
  auto& p = *static_cast<Instance*>(self);
  switch (p.mode) {
    case 1: throw std::runtime_error("misbehave: mode 1 throws from update");
    case 2: segfault(); break;  // SIGSEGV
    case 3:
      for (;;) asm volatile("" ::: "memory");  // spins, never returns
    case 4: {
      const auto ns = static_cast<long long>(p.slow_ms * 1e6);
      timespec ts{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
      nanosleep(&ts, nullptr);
      break;
    }
    default: break;
  }
  for (std::uint32_t i = 0; i < p.n; ++i) {
    out->joint_mode[i] = LEGD_JOINT_MODE_IMPEDANCE;
    out->tau[i] = p.tau[i];
    out->q_des[i] = p.hold[i];
    out->kp[i] = 200.0;
    out->kd[i] = 5.0;
  }
  for (int f = 0; f < LEGD_NUM_FEET; ++f) out->status.contact[f] = 1;
  return LEGD_STATUS_OK;
}

std::int32_t deactivate(void*) { return LEGD_STATUS_OK; }

std::uint32_t param_count(const void*) { return 2; }
std::int32_t param_describe(const void*, std::uint32_t index, legd_param_desc* d) {
  if (index >= 2) return LEGD_STATUS_INVALID_ARGUMENT;
  *d = legd_param_desc{};
  if (index == 0) {
    std::strcpy(d->name, "mode");
    std::strcpy(d->unit, "-");
    std::strcpy(d->description, "0 healthy, 1 throw, 2 segfault, 3 hang, 4 slow");
    d->max = 4.0;
    d->flags = LEGD_PARAM_INTEGER;
  } else {
    std::strcpy(d->name, "slow_ms");
    std::strcpy(d->unit, "ms");
    std::strcpy(d->description, "duration of a slow update (mode 4)");
    d->max = 5000.0;
    d->default_value = 20.0;
  }
  return LEGD_STATUS_OK;
}
std::int32_t param_get(const void* self, std::uint32_t index, double* value) {
  const auto& p = *static_cast<const Instance*>(self);
  if (index >= 2) return LEGD_STATUS_INVALID_ARGUMENT;
  *value = index == 0 ? p.mode : p.slow_ms;
  return LEGD_STATUS_OK;
}
std::int32_t param_set(void* self, std::uint32_t index, double value) {
  auto& p = *static_cast<Instance*>(self);
  if (index >= 2) return LEGD_STATUS_INVALID_ARGUMENT;
  if (index == 0) p.mode = static_cast<int>(value);
  else p.slow_ms = value;
  return LEGD_STATUS_OK;
}

legd_controller_api make_table() {
  legd_controller_api api{};
  api.abi_version = LEGD_CONTROLLER_ABI_VERSION;
  api.sizeof_api = sizeof(legd_controller_api);
  api.sizeof_robot_info = sizeof(legd_robot_info);
  api.sizeof_robot_state = sizeof(legd_robot_state);
  api.sizeof_controller_output = sizeof(legd_controller_output);
  api.sizeof_param_desc = sizeof(legd_param_desc);
  api.name = "misbehave";
  api.version = "1.0.0";
  api.create = &create;
  api.configure = &configure;
  api.activate = &activate;
  api.update = &update;
  api.deactivate = &deactivate;
  api.destroy = &destroy;
  api.param_count = &param_count;
  api.param_describe = &param_describe;
  api.param_get = &param_get;
  api.param_set = &param_set;
  return api;
}

const legd_controller_api table = make_table();

}  // namespace

extern "C" LEGD_PLUGIN_EXPORT const legd_controller_api* legd_controller_entry(void) { return &table; }
