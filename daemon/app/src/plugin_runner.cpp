// PluginRunner (plugin_runner.hpp): the controller plugin on a worker thread, every call
// bounded by a deadline, a crash parked on the worker.
#include "legd/daemon/app/plugin_runner.hpp"

#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace legd::daemon {
namespace {

std::int64_t now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// The worker thread's runner (null on every other thread), for the fatal-signal handler.
struct CrashSlot {
  std::atomic<int>* signal = nullptr;
  sem_t* done = nullptr;
};
thread_local CrashSlot t_crash_slot;

constexpr int kFatalSignals[] = {SIGSEGV, SIGBUS, SIGILL, SIGFPE};

extern "C" void on_fatal_signal(int sig, siginfo_t* /*info*/, void* /*context*/) {
  const CrashSlot slot = t_crash_slot;
  if (slot.signal == nullptr) {
    // Not the plugin's thread: a crash of legd itself. Die as the signal says (core dump).
    ::signal(sig, SIG_DFL);
    ::raise(sig);
    return;
  }
  // The plugin crashed on its worker: tell the waiting real-time thread (sem_post is
  // async-signal-safe) and park this thread for good. Returning would re-run the fault.
  slot.signal->store(sig, std::memory_order_release);
  ::sem_post(slot.done);
  for (;;) ::pause();
}

void install_fatal_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction sa{};
    sa.sa_sigaction = on_fatal_signal;
    sa.sa_flags = SA_SIGINFO | SA_ONSTACK;
    sigemptyset(&sa.sa_mask);
    for (int s : kFatalSignals) ::sigaction(s, &sa, nullptr);
  });
}

}  // namespace

const char* plugin_outcome_name(PluginOutcome o) noexcept {
  switch (o) {
    case PluginOutcome::kOk: return "ok";
    case PluginOutcome::kOverrun: return "overrun";
    case PluginOutcome::kCrashed: return "crashed";
    case PluginOutcome::kBusy: return "busy";
  }
  return "unknown";
}

PluginRunner::PluginRunner(std::int64_t budget_us, std::int64_t wait_us)
    : budget_us_(budget_us), wait_us_(wait_us < budget_us ? budget_us : wait_us) {
  if (budget_us <= 0) throw std::invalid_argument("PluginRunner: the update budget must be > 0 us");
  if (::sem_init(&job_sem_, 0, 0) != 0 || ::sem_init(&done_sem_, 0, 0) != 0) {
    throw std::runtime_error(std::string("PluginRunner: sem_init: ") + std::strerror(errno));
  }
}

PluginRunner::~PluginRunner() {
  if (started_) {
    if (busy()) {
      // A hung or crashed plugin: it cannot be joined. Leave it; the process must end
      // with std::_Exit (see abandoned()).
      abandoned_ = true;
      worker_.detach();
      return;
    }
    stop_.store(true, std::memory_order_release);
    ::sem_post(&job_sem_);
    worker_.join();
  }
  ::sem_destroy(&job_sem_);
  ::sem_destroy(&done_sem_);
}

void PluginRunner::start() {
  if (started_) return;
  install_fatal_handlers();
  worker_ = std::thread([this] { worker_loop(); });
  // One SCHED_FIFO priority below the caller (the real-time thread), on its CPUs.
  int policy = 0;
  sched_param param{};
  if (::pthread_getschedparam(::pthread_self(), &policy, &param) == 0 && policy == SCHED_FIFO &&
      param.sched_priority > 1) {
    param.sched_priority -= 1;
    (void)::pthread_setschedparam(worker_.native_handle(), SCHED_FIFO, &param);
  }
  if (::pthread_getschedparam(worker_.native_handle(), &policy, &param) == 0) {
    policy_ = policy;
    priority_ = param.sched_priority;
  }
  started_ = true;
}

bool PluginRunner::busy() const noexcept {
  return crash_signal() != 0 ||
         done_seq_.load(std::memory_order_acquire) != job_seq_.load(std::memory_order_relaxed);
}

void PluginRunner::worker_loop() noexcept {
  // Signals for the process go to the other threads; a crash here is parked (above) on
  // an alternate stack, so that a stack overflow is caught too.
  sigset_t async;
  sigemptyset(&async);
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGPIPE}) sigaddset(&async, s);
  (void)::pthread_sigmask(SIG_BLOCK, &async, nullptr);
  static constexpr std::size_t kAltStack = 64 * 1024;
  auto alt = std::make_unique<char[]>(kAltStack);
  stack_t ss{};
  ss.ss_sp = alt.get();
  ss.ss_size = kAltStack;
  (void)::sigaltstack(&ss, nullptr);
  t_crash_slot = {&crash_signal_, &done_sem_};

  std::uint64_t served = 0;
  for (;;) {
    while (::sem_wait(&job_sem_) != 0 && errno == EINTR) {
    }
    if (stop_.load(std::memory_order_acquire)) break;
    const std::uint64_t seq = job_seq_.load(std::memory_order_acquire);
    if (seq == served) continue;
    Job& j = job_;
    if (hook_enter_ != nullptr) hook_enter_(hook_context_);
    const std::int64_t t0 = now_ns();
    Done d;
    switch (j.kind) {
      case PluginCall::kActivate: d.status = j.instance->activate(j.state); break;
      case PluginCall::kUpdate: d.status = j.instance->update(j.state, out_); break;
      case PluginCall::kDeactivate: d.status = j.instance->deactivate(); break;
      case PluginCall::kSetParam: d.status = j.instance->set_param(j.index, j.value); break;
      case PluginCall::kGetParam: d.status = j.instance->get_param(j.index, d.value); break;
    }
    d.elapsed_ns = now_ns() - t0;
    if (hook_leave_ != nullptr) hook_leave_(hook_context_);
    if (demoted_.exchange(false)) {  // back from a call that overran: our own scheduling again
      sched_param p{};
      p.sched_priority = priority_;
      (void)::pthread_setschedparam(::pthread_self(), policy_, &p);
    }
    done_ = d;
    served = seq;
    done_seq_.store(seq, std::memory_order_release);
    ::sem_post(&done_sem_);
  }
  t_crash_slot = {};
  ss.ss_flags = SS_DISABLE;
  (void)::sigaltstack(&ss, nullptr);
}

PluginCallResult PluginRunner::call(PluginCall kind, controller::ControllerInstance& instance,
                                    const legd_robot_state* state, legd_controller_output* out,
                                    std::uint32_t index, double value) noexcept {
  PluginCallResult r;
  r.status = LEGD_STATUS_FAILED;
  if (!started_) {  // no worker: on the caller's thread, uncontained (see start())
    const std::int64_t t0 = now_ns();
    switch (kind) {
      case PluginCall::kActivate: r.status = instance.activate(*state); break;
      case PluginCall::kUpdate: r.status = instance.update(*state, *out); break;
      case PluginCall::kDeactivate: r.status = instance.deactivate(); break;
      case PluginCall::kSetParam: r.status = instance.set_param(index, value); break;
      case PluginCall::kGetParam: r.status = instance.get_param(index, r.value); break;
    }
    r.elapsed_us = (now_ns() - t0) / 1000;
    if (r.elapsed_us > budget_us_) {
      r.outcome = PluginOutcome::kOverrun;
      r.status = LEGD_STATUS_FAILED;
    }
    return r;
  }
  if (const int sig = crash_signal(); sig != 0) {
    r.outcome = PluginOutcome::kBusy;
    r.signal = sig;
    return r;
  }
  if (busy()) {
    r.outcome = PluginOutcome::kBusy;
    r.elapsed_us = (now_ns() - job_start_ns_.load(std::memory_order_relaxed)) / 1000;
    return r;
  }
  // A completion of an earlier, late call may still be posted: drop it.
  while (::sem_trywait(&done_sem_) == 0) {
  }
  if (demoted_.exchange(false)) {  // the late call came back before the worker saw its demotion
    sched_param p{};
    p.sched_priority = priority_;
    (void)::pthread_setschedparam(worker_.native_handle(), policy_, &p);
  }
  job_.kind = kind;
  job_.instance = &instance;
  if (state != nullptr) job_.state = *state;
  job_.index = index;
  job_.value = value;
  const std::int64_t start = now_ns();
  job_start_ns_.store(start, std::memory_order_relaxed);
  const std::uint64_t seq = job_seq_.load(std::memory_order_relaxed) + 1;
  job_seq_.store(seq, std::memory_order_release);
  ::sem_post(&job_sem_);

  const std::int64_t deadline = start + wait_us_ * 1000;
  const timespec abs{static_cast<time_t>(deadline / 1'000'000'000), static_cast<long>(deadline % 1'000'000'000)};
  while (done_seq_.load(std::memory_order_acquire) != seq && crash_signal() == 0) {
    if (::sem_clockwait(&done_sem_, CLOCK_MONOTONIC, &abs) != 0 && errno == ETIMEDOUT) break;
  }
  if (done_seq_.load(std::memory_order_acquire) == seq) {
    r.elapsed_us = done_.elapsed_ns / 1000;
    r.value = done_.value;
    if (done_.elapsed_ns > budget_us_ * 1000) {
      r.outcome = PluginOutcome::kOverrun;
      return r;
    }
    r.outcome = PluginOutcome::kOk;
    r.status = done_.status;
    if (kind == PluginCall::kUpdate && out != nullptr) *out = out_;
    return r;
  }
  r.elapsed_us = (now_ns() - start) / 1000;
  if (const int sig = crash_signal(); sig != 0) {
    r.outcome = PluginOutcome::kCrashed;
    r.signal = sig;
  } else {
    r.outcome = PluginOutcome::kOverrun;
    // Not back: late or hung. A hung plugin that spins must not starve the daemon.
    if (!demoted_.exchange(true)) {
      sched_param idle{};
      (void)::pthread_setschedparam(worker_.native_handle(), SCHED_IDLE, &idle);
    }
  }
  return r;
}

}  // namespace legd::daemon
