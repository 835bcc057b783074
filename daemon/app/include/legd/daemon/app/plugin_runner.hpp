#pragma once
// PluginRunner: every call into the controller plugin, contained. The real-time thread
// never calls the plugin itself: it hands each call (activate, update, deactivate,
// set_param, get_param) to one plugin worker thread and waits for the result until a
// deadline. Whatever the plugin does, the real-time thread gets its tick back by then:
//
//   the plugin returns in time        the result (a throw is caught by the loader:
//                                     controller::kStatusThrew)
//   it returns, but took longer than  kOverrun (the output is not used)
//   the budget
//   it does not return by the wait    kOverrun; the worker stays busy (late or hung) and
//   deadline                          every later call is refused with kBusy until it
//                                     returns, if it ever does
//   it crashes (SIGSEGV, SIGBUS,      kCrashed with the signal; the worker thread is
//   SIGILL, SIGFPE on the worker)     parked for good (the handler never returns), the
//                                     process lives on
//
// The daemon turns each non-OK outcome into a plugin fault (DAMPING) in the same tick, so
// the drives get DAMPING's commands at most `wait` after the call began. Why a worker
// thread in this process rather than the plugin in a process of its own:
// docs/daemon.md, "Plugin containment".
//
// The worker is made by start(), on the calling thread's scheduling and affinity (the
// daemon starts it from the real-time thread after its set-up) one SCHED_FIFO priority
// below it, so that the real-time thread wakes from its bounded wait even while a hung
// plugin spins on the same CPU. A call that does not come back by the wait deadline gets
// its worker demoted to SCHED_IDLE (one system call, on that fault only), so a spinning
// plugin takes only CPU time nobody else wants; a late call that does come back restores
// the worker's own scheduling before it takes the next.
//
// Real-time safe: call() (no allocation, lock or log; two futex operations on the
// semaphores, and the bounded wait), the accessors. Not real-time safe: construction,
// start(), the destructor (joins a worker that is idle; abandons one that is not, see
// abandoned()).
#include <sched.h>
#include <semaphore.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include "legd/controller/loader.hpp"

namespace legd::daemon {

enum class PluginOutcome : std::uint8_t {
  kOk = 0,    ///< returned in time; `status` is the plugin's
  kOverrun,   ///< took longer than the budget, or gave no result by the wait deadline
  kCrashed,   ///< a fatal signal on the worker (`signal`)
  kBusy,      ///< refused: the worker still runs an earlier call (late or hung) or crashed
};

struct PluginCallResult {
  PluginOutcome outcome = PluginOutcome::kOk;
  controller::Status status = LEGD_STATUS_OK;  ///< the plugin's (kOk), else LEGD_STATUS_FAILED
  std::int64_t elapsed_us = 0;  ///< [us] the call's time (so far, for a call not back)
  int signal = 0;               ///< kCrashed: the signal number
  double value = 0.0;           ///< kGetParam: the value read
  [[nodiscard]] bool ok() const noexcept {
    return outcome == PluginOutcome::kOk && status == LEGD_STATUS_OK;
  }
};

enum class PluginCall : std::uint8_t { kActivate, kUpdate, kDeactivate, kSetParam, kGetParam };

class PluginRunner {
 public:
  /// `budget_us`: a call that takes longer is an overrun. `wait_us` (>= budget_us): how
  /// long the caller waits for a result before it gives up on the call.
  PluginRunner(std::int64_t budget_us, std::int64_t wait_us);
  ~PluginRunner();
  PluginRunner(const PluginRunner&) = delete;
  PluginRunner& operator=(const PluginRunner&) = delete;

  /// Starts the worker (see above). Idempotent. Not real-time safe.
  void start();

  /// One call into `instance`, on the worker. `state`/`out` for kActivate, kUpdate;
  /// `index`/`value` for the parameter calls. `out` is written only by a call that comes
  /// back in time (a late update writes into the runner's own buffer, never into `out`).
  /// Real-time safe.
  PluginCallResult call(PluginCall kind, controller::ControllerInstance& instance,
                        const legd_robot_state* state = nullptr, legd_controller_output* out = nullptr,
                        std::uint32_t index = 0, double value = 0.0) noexcept;

  /// A call is still running on the worker (it overran), or the worker crashed: the
  /// plugin cannot be called (nor destroyed) now. Real-time safe.
  [[nodiscard]] bool busy() const noexcept;
  [[nodiscard]] int crash_signal() const noexcept { return crash_signal_.load(std::memory_order_acquire); }
  [[nodiscard]] std::int64_t budget_us() const noexcept { return budget_us_; }
  [[nodiscard]] std::int64_t wait_us() const noexcept { return wait_us_; }
  /// The destructor left a busy or crashed worker running (detached): the process must
  /// end without unloading the plugin (std::_Exit), as legd does.
  [[nodiscard]] bool abandoned() const noexcept { return abandoned_; }

  /// Test hooks run on the worker around every call (e.g. to count its allocations).
  /// Set before start(). Not real-time safe.
  void set_worker_hooks(void (*enter)(void*), void (*leave)(void*), void* context) noexcept {
    hook_enter_ = enter;
    hook_leave_ = leave;
    hook_context_ = context;
  }

 private:
  struct Job {
    PluginCall kind = PluginCall::kUpdate;
    controller::ControllerInstance* instance = nullptr;
    legd_robot_state state{};
    std::uint32_t index = 0;
    double value = 0.0;
  };
  struct Done {
    controller::Status status = LEGD_STATUS_OK;
    double value = 0.0;
    std::int64_t elapsed_ns = 0;
  };
  void worker_loop() noexcept;

  const std::int64_t budget_us_;
  const std::int64_t wait_us_;
  sem_t job_sem_{};
  sem_t done_sem_{};
  Job job_{};                        // written by the caller when the worker is idle
  Done done_{};                      // written by the worker before done_seq_
  legd_controller_output out_{};     // the worker's output buffer
  std::atomic<std::uint64_t> job_seq_{0};
  std::atomic<std::uint64_t> done_seq_{0};
  std::atomic<std::int64_t> job_start_ns_{0};
  std::atomic<int> crash_signal_{0};
  std::atomic<bool> stop_{false};
  std::atomic<bool> demoted_{false};  // SCHED_IDLE since a call overran its wait
  int policy_ = SCHED_OTHER;          // the worker's own scheduling (set in start())
  int priority_ = 0;
  std::thread worker_;
  bool started_ = false;
  bool abandoned_ = false;
  void (*hook_enter_)(void*) = nullptr;
  void (*hook_leave_)(void*) = nullptr;
  void* hook_context_ = nullptr;
};

/// Name of an outcome ("ok", "overrun", "crashed", "busy"). Real-time safe.
[[nodiscard]] const char* plugin_outcome_name(PluginOutcome o) noexcept;

}  // namespace legd::daemon
