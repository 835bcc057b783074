// setup_realtime: every step reports its own result; failures name the step and the
// reason; the arming rule. Runs on threads of its own so the test's main thread keeps
// its scheduling. Whether this machine grants SCHED_FIFO or mlockall is not asserted
// (only that the report is truthful): timing is never asserted either.
#include "legd/daemon/rt_setup.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <thread>

#include "legd/config/config.hpp"

namespace legd::daemon {
namespace {

template <class F>
RtSetupResult on_thread(F f) {
  RtSetupResult r;
  std::thread t([&] { r = f(); });
  t.join();
  return r;
}

TEST(RtSetup, SkippedStepsAreReportedAndDoNotCountAsOk) {
  RtSetupOptions o;
  o.prefault_stack_bytes = 64 * 1024;
  o.lock_memory = false;
  o.priority = 0;
  o.cpus = {};
  const RtSetupResult r = on_thread([&] { return setup_realtime(o); });
  EXPECT_TRUE(r.steps[0].attempted);
  EXPECT_TRUE(r.steps[0].ok) << r.steps[0].message;
  for (std::size_t s = 1; s < kRtStepCount; ++s) {
    EXPECT_FALSE(r.steps[s].attempted);
    EXPECT_FALSE(r.steps[s].ok);
  }
  EXPECT_FALSE(r.all_ok());
  ASSERT_NE(r.first_failure(), nullptr);
  EXPECT_EQ(r.first_failure()->step, RtStep::kLockMemory);
  EXPECT_FALSE(r.may_arm(false));
  EXPECT_TRUE(r.may_arm(true));  // a development run goes on
}

TEST(RtSetup, ABadPriorityFailsTheSchedulerStepWithItsReason) {
  RtSetupOptions o;
  o.prefault_stack_bytes = 0;
  o.lock_memory = false;
  o.priority = 100;
  const RtSetupResult r = on_thread([&] { return setup_realtime(o); });
  const RtStepResult& s = r.steps[static_cast<std::size_t>(RtStep::kScheduler)];
  EXPECT_TRUE(s.attempted);
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.error, EINVAL);
  EXPECT_EQ(s.message, "failed: SCHED_FIFO priority 100 outside [1, 99]");
  EXPECT_NE(r.describe().find("scheduler: failed: SCHED_FIFO priority 100"), std::string::npos);
}

TEST(RtSetup, ANonexistentCpuFailsTheAffinityStep) {
  RtSetupOptions o;
  o.prefault_stack_bytes = 0;
  o.lock_memory = false;
  o.priority = 0;
  o.cpus = {0, 5000};
  const RtSetupResult r = on_thread([&] { return setup_realtime(o); });
  const RtStepResult& s = r.steps[static_cast<std::size_t>(RtStep::kAffinity)];
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.error, EINVAL);
  EXPECT_NE(s.message.find("CPU 5000"), std::string::npos) << s.message;
}

TEST(RtSetup, PrefaultingMoreThanHalfTheStackIsRefused) {
  RtSetupResult r;
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstacksize(&attr, 256 * 1024);
  pthread_t th;
  auto body = [](void* arg) -> void* {
    RtSetupOptions o;
    o.prefault_stack_bytes = 1024 * 1024;
    o.lock_memory = false;
    o.priority = 0;
    *static_cast<RtSetupResult*>(arg) = setup_realtime(o);
    return nullptr;
  };
  ASSERT_EQ(pthread_create(&th, &attr, body, &r), 0);
  pthread_join(th, nullptr);
  pthread_attr_destroy(&attr);
  EXPECT_FALSE(r.steps[0].ok);
  EXPECT_EQ(r.steps[0].error, EINVAL);
  EXPECT_NE(r.steps[0].message.find("1048576 bytes asked"), std::string::npos)
      << r.steps[0].message;
}

// Everything asked for: each step either worked (and the thread shows it) or failed
// with an errno and a message. Which one depends on the machine's privileges.
TEST(RtSetup, TheFullSetupReportsTruthfully) {
  RtSetupOptions o;
  o.priority = 1;
  o.cpus = {0};
  int policy = -1;
  sched_param param{};
  cpu_set_t set;
  CPU_ZERO(&set);
  RtSetupResult r;
  std::thread t([&] {
    r = setup_realtime(o);
    pthread_getschedparam(pthread_self(), &policy, &param);
    pthread_getaffinity_np(pthread_self(), sizeof set, &set);
  });
  t.join();
  munlockall();
  std::printf("%s", r.describe().c_str());
  for (const RtStepResult& s : r.steps) {
    EXPECT_TRUE(s.attempted) << rt_step_name(s.step);
    EXPECT_EQ(s.ok, s.error == 0) << rt_step_name(s.step) << ": " << s.message;
    EXPECT_FALSE(s.message.empty());
  }
  if (r.steps[2].ok) {
    EXPECT_EQ(policy, SCHED_FIFO);
    EXPECT_EQ(param.sched_priority, 1);
  }
  if (r.steps[3].ok) {
    EXPECT_EQ(CPU_COUNT(&set), 1);
    EXPECT_TRUE(CPU_ISSET(0, &set));
  }
  EXPECT_EQ(r.may_arm(false), r.all_ok());
}

TEST(RtSetup, OptionsFromTheLoopConfig) {
  config::LoopConfig loop;
  loop.rt_priority = 80;
  loop.cpu_affinity = {1};
  const RtSetupOptions o = rt_options_from(loop);
  EXPECT_EQ(o.priority, 80);
  EXPECT_EQ(o.cpus, std::vector<int>{1});
  EXPECT_TRUE(o.lock_memory);
  EXPECT_GT(o.prefault_stack_bytes, 0u);
}

}  // namespace
}  // namespace legd::daemon
