#pragma once
// Real-time set-up of the calling thread, in the house order: prefault the stack, lock
// memory (mlockall(MCL_CURRENT | MCL_FUTURE)), SCHED_FIFO at a priority, CPU affinity.
// Each step is tried even if an earlier one failed, and each reports its own result, so
// that the daemon can say exactly what is missing and refuse to arm the drives unless
// the configuration says it is a development run (loop.development_run).
//
// Not real-time safe: call once, on the real-time thread, before its loop starts (it
// makes system calls and builds strings).

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace legd::config {
struct LoopConfig;
}

namespace legd::daemon {

enum class RtStep : std::uint8_t {
  kPrefaultStack = 0,
  kLockMemory = 1,
  kScheduler = 2,  ///< SCHED_FIFO at the priority
  kAffinity = 3,
};
inline constexpr std::size_t kRtStepCount = 4;
[[nodiscard]] const char* rt_step_name(RtStep s) noexcept;  ///< "prefault stack", ...

struct RtSetupOptions {
  std::size_t prefault_stack_bytes = 256 * 1024;  ///< touched once; 0 skips the step
  bool lock_memory = true;                        ///< false skips mlockall
  int priority = 80;                              ///< SCHED_FIFO [1, 99]; 0 skips the step
  std::vector<int> cpus;                          ///< allowed CPUs; empty skips the step
};

/// RtSetupOptions from legd.yaml's loop section (rt_priority, cpu_affinity).
RtSetupOptions rt_options_from(const config::LoopConfig& loop);

struct RtStepResult {
  RtStep step = RtStep::kPrefaultStack;
  bool attempted = false;  ///< false: skipped by the options
  bool ok = false;         ///< attempted and succeeded
  int error = 0;           ///< errno (or the pthread error) when it failed
  std::string message;     ///< what was done, or why it failed, one line
};

struct RtSetupResult {
  std::array<RtStepResult, kRtStepCount> steps{};
  /// Every step attempted and ok (a skipped step counts as not ok: the daemon asked for it).
  [[nodiscard]] bool all_ok() const noexcept;
  /// The first step that failed or was skipped, or nullptr.
  [[nodiscard]] const RtStepResult* first_failure() const noexcept;
  /// The daemon may arm the drives: all_ok(), or development_run.
  [[nodiscard]] bool may_arm(bool development_run) const noexcept {
    return all_ok() || development_run;
  }
  /// One line per step, e.g. "scheduler: failed: SCHED_FIFO priority 80: Operation not
  /// permitted (needs root or CAP_SYS_NICE, or an rtprio limit)".
  [[nodiscard]] std::string describe() const;
};

/// Applies the options to the calling thread (mlockall applies to the whole process).
RtSetupResult setup_realtime(const RtSetupOptions& options);

}  // namespace legd::daemon
