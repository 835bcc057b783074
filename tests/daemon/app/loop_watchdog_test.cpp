// LoopWatchdog (issue 14): WATCHDOG=1 only while the loop's progress counter moves, from
// a thread of its own. A fake systemd: NOTIFY_SOCKET is a datagram socket of this test,
// which counts the WATCHDOG=1 it receives. The daemon end to end (a stalled telemetry
// thread does not stop it) is tests/daemon/vcan/safety_test.sh.
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "legd/daemon/app/loop_watchdog.hpp"

namespace legd::daemon {
namespace {

class FakeSystemd {
 public:
  FakeSystemd() {
    path_ = "/tmp/legd-notify-" + std::to_string(::getpid());
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strncpy(a.sun_path, path_.c_str(), sizeof a.sun_path - 1);
    ::unlink(path_.c_str());
    EXPECT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a), 0) << std::strerror(errno);
    ::setenv("NOTIFY_SOCKET", path_.c_str(), 1);
  }
  ~FakeSystemd() {
    ::close(fd_);
    ::unlink(path_.c_str());
    ::unsetenv("NOTIFY_SOCKET");
  }
  /// WATCHDOG=1 datagrams received within `ms`.
  int count_for(int ms) {
    int n = 0;
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
      if (left.count() <= 0) break;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char buf[256];
      const ssize_t got = ::recv(fd_, buf, sizeof buf - 1, 0);
      if (got > 0 && std::string(buf, static_cast<std::size_t>(got)).find("WATCHDOG=1") != std::string::npos) ++n;
    }
    return n;
  }

 private:
  std::string path_;
  int fd_ = -1;
};

TEST(LoopWatchdog, PetsOnlyWhileTheLoopMakesProgress) {
  FakeSystemd systemd;
  std::atomic<std::uint64_t> progress{0};
  std::atomic<bool> ticking{true}, quit{false};
  std::thread loop([&] {
    while (!quit) {
      if (ticking) progress.fetch_add(1);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  LoopWatchdog dog(progress);
  ASSERT_TRUE(dog.start(std::chrono::milliseconds(20)));
  const int alive = systemd.count_for(400);  // ~20 expected
  ticking = false;                            // the loop hangs
  (void)systemd.count_for(50);                // at most one pet in flight
  const int hung = systemd.count_for(400);
  ticking = true;                             // and comes back
  const int back = systemd.count_for(400);
  quit = true;
  loop.join();
  dog.stop();
  std::printf("FIGURE watchdog.pets_alive %d count\nFIGURE watchdog.pets_hung %d count\n", alive, hung);
  EXPECT_GE(alive, 5);
  EXPECT_EQ(hung, 0) << "WATCHDOG=1 while the loop made no progress";
  EXPECT_GE(back, 5);
}

TEST(LoopWatchdog, StaysOffWithoutASystemdWatchdog) {
  ::unsetenv("WATCHDOG_USEC");
  std::atomic<std::uint64_t> progress{0};
  LoopWatchdog dog(progress);
  EXPECT_FALSE(dog.start());
}

TEST(LoopWatchdog, TakesAQuarterOfWatchdogUsec) {
  FakeSystemd systemd;
  ::setenv("WATCHDOG_USEC", "400000", 1);
  std::atomic<std::uint64_t> progress{0};
  LoopWatchdog dog(progress);
  EXPECT_TRUE(dog.start());
  EXPECT_EQ(dog.interval().count(), 100'000);
  dog.stop();
  ::unsetenv("WATCHDOG_USEC");
}

}  // namespace
}  // namespace legd::daemon
