// setup_realtime (rt_setup.hpp).
#include "legd/daemon/rt_setup.hpp"

#include <alloca.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

#include "legd/config/config.hpp"

namespace legd::daemon {

namespace {

std::string error_text(int err) {
  char buf[128];
  // GNU strerror_r returns the message (possibly not in buf).
  return ::strerror_r(err, buf, sizeof buf);
}

// Touches `bytes` of stack below the caller's frame, one write per page, so the pages
// are mapped (and, with mlockall, locked) before the loop needs them. noinline, so the
// alloca'd block is this call's own frame; volatile, so the writes are not removed.
__attribute__((noinline)) void touch_stack(std::size_t bytes) {
  constexpr std::size_t kPage = 4096;
  auto* block = static_cast<volatile unsigned char*>(alloca(bytes));
  for (std::size_t i = 0; i < bytes; i += kPage) block[i] = 0;
  block[bytes - 1] = 0;
}

RtStepResult prefault(std::size_t bytes) {
  RtStepResult r{RtStep::kPrefaultStack, bytes > 0, false, 0, {}};
  if (bytes == 0) {
    r.message = "skipped (0 bytes)";
    return r;
  }
  pthread_attr_t attr;
  std::size_t stack_size = 0;
  if (pthread_getattr_np(pthread_self(), &attr) == 0) {
    void* addr = nullptr;
    pthread_attr_getstack(&attr, &addr, &stack_size);
    pthread_attr_destroy(&attr);
  }
  // Leave room for the frames above us: never touch more than half the stack.
  if (stack_size != 0 && bytes > stack_size / 2) {
    r.error = EINVAL;
    r.message = "failed: " + std::to_string(bytes) + " bytes asked, the thread's stack has " +
                std::to_string(stack_size);
    return r;
  }
  touch_stack(bytes);
  r.ok = true;
  r.message = "touched " + std::to_string(bytes) + " bytes";
  return r;
}

RtStepResult lock_memory(bool enabled) {
  RtStepResult r{RtStep::kLockMemory, enabled, false, 0, {}};
  if (!enabled) {
    r.message = "skipped";
    return r;
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    r.error = errno;
    r.message = "failed: mlockall(MCL_CURRENT | MCL_FUTURE): " + error_text(r.error) +
                (r.error == ENOMEM || r.error == EPERM
                     ? " (needs root or CAP_IPC_LOCK, or a larger RLIMIT_MEMLOCK)"
                     : "");
    return r;
  }
  r.ok = true;
  r.message = "mlockall(MCL_CURRENT | MCL_FUTURE)";
  return r;
}

RtStepResult scheduler(int priority) {
  RtStepResult r{RtStep::kScheduler, priority != 0, false, 0, {}};
  if (priority == 0) {
    r.message = "skipped";
    return r;
  }
  const int lo = sched_get_priority_min(SCHED_FIFO);
  const int hi = sched_get_priority_max(SCHED_FIFO);
  if (priority < lo || priority > hi) {
    r.error = EINVAL;
    r.message = "failed: SCHED_FIFO priority " + std::to_string(priority) + " outside [" +
                std::to_string(lo) + ", " + std::to_string(hi) + "]";
    return r;
  }
  sched_param param{};
  param.sched_priority = priority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (err != 0) {
    r.error = err;
    r.message = "failed: SCHED_FIFO priority " + std::to_string(priority) + ": " + error_text(err) +
                (err == EPERM ? " (needs root or CAP_SYS_NICE, or an rtprio limit)" : "");
    return r;
  }
  r.ok = true;
  r.message = "SCHED_FIFO priority " + std::to_string(priority);
  return r;
}

RtStepResult affinity(const std::vector<int>& cpus) {
  RtStepResult r{RtStep::kAffinity, !cpus.empty(), false, 0, {}};
  if (cpus.empty()) {
    r.message = "skipped (any CPU)";
    return r;
  }
  std::string list;
  cpu_set_t set;
  CPU_ZERO(&set);
  for (const int cpu : cpus) {
    if (!list.empty()) list += ',';
    list += std::to_string(cpu);
    if (cpu < 0 || cpu >= CPU_SETSIZE) {
      r.error = EINVAL;
      r.message = "failed: CPU " + std::to_string(cpu) + " outside [0, " +
                  std::to_string(CPU_SETSIZE) + ")";
      return r;
    }
    CPU_SET(cpu, &set);
  }
  const int err = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
  if (err != 0) {
    r.error = err;
    r.message = "failed: CPUs {" + list + "}: " + error_text(err) +
                (err == EINVAL ? " (no such CPU online?)" : "");
    return r;
  }
  r.ok = true;
  r.message = "CPUs {" + list + "}";
  return r;
}

}  // namespace

const char* rt_step_name(RtStep s) noexcept {
  switch (s) {
    case RtStep::kPrefaultStack: return "prefault stack";
    case RtStep::kLockMemory: return "lock memory";
    case RtStep::kScheduler: return "scheduler";
    case RtStep::kAffinity: return "affinity";
  }
  return "unknown";
}

RtSetupOptions rt_options_from(const config::LoopConfig& loop) {
  RtSetupOptions o;
  o.priority = loop.rt_priority;
  o.cpus = loop.cpu_affinity;
  return o;
}

bool RtSetupResult::all_ok() const noexcept { return first_failure() == nullptr; }

const RtStepResult* RtSetupResult::first_failure() const noexcept {
  for (const RtStepResult& s : steps) {
    if (!s.ok) return &s;
  }
  return nullptr;
}

std::string RtSetupResult::describe() const {
  std::string out;
  for (const RtStepResult& s : steps) {
    out += rt_step_name(s.step);
    out += ": ";
    out += s.ok ? "ok: " : "";
    out += s.message;
    out += '\n';
  }
  return out;
}

RtSetupResult setup_realtime(const RtSetupOptions& options) {
  RtSetupResult r;
  r.steps[0] = prefault(options.prefault_stack_bytes);
  r.steps[1] = lock_memory(options.lock_memory);
  r.steps[2] = scheduler(options.priority);
  r.steps[3] = affinity(options.cpus);
  return r;
}

}  // namespace legd::daemon
