#pragma once
// A child process for the tool tests: the real CLI binary, its stdout and stderr
// collected by a thread (so a chatty child never blocks on a full pipe), its exit
// status, and a deadline after which it is killed. Test code, not real-time.

#include <sys/types.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

namespace legd::lcm_tools::testing {

struct ChildResult {
  int status = -1;         ///< exit status; 128 + signal if killed by one
  bool timed_out = false;  ///< killed because it ran past the deadline
  std::string out;         ///< everything it wrote to stdout
  std::string err;         ///< everything it wrote to stderr
};

class Child {
 public:
  /// Starts `exe` with `args`; throws std::runtime_error if it cannot.
  Child(const std::string& exe, const std::vector<std::string>& args);
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  /// Sends `signal` (e.g. SIGINT, as Ctrl-C) to the running child.
  void send_signal(int signal);
  /// Waits for the child to exit, killing it (SIGKILL) after `timeout`.
  ChildResult finish(std::chrono::milliseconds timeout);

 private:
  void collect(int out_fd, int err_fd);
  pid_t pid_ = -1;
  std::thread reader_;
  ChildResult result_;
  bool finished_ = false;
};

/// Starts and finishes in one call.
ChildResult run_tool(const std::string& exe, const std::vector<std::string>& args,
                     std::chrono::milliseconds timeout = std::chrono::seconds(20));

/// A command line a tool must refuse, and what its error message must say.
struct UsageCase {
  std::vector<std::string> args;
  std::string message;
};

/// gtest expectations: each case exits 2 with `message` on stderr.
void expect_usage_errors(const std::string& exe, const std::vector<UsageCase>& cases);

}  // namespace legd::lcm_tools::testing
