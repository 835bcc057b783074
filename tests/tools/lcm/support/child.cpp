// Child processes for the tool tests (child.hpp).

#include "child.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace legd::lcm_tools::testing {

Child::Child(const std::string& exe, const std::vector<std::string>& args) {
  int out_pipe[2];
  int err_pipe[2];
  if (pipe2(out_pipe, O_CLOEXEC) != 0 || pipe2(err_pipe, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], STDERR_FILENO);
  std::vector<std::string> argv_text = {exe};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int spawned = posix_spawn(&pid_, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(out_pipe[1]);
  close(err_pipe[1]);
  if (spawned != 0) {
    close(out_pipe[0]);
    close(err_pipe[0]);
    throw std::runtime_error("cannot start " + exe + ": " + std::strerror(spawned));
  }
  reader_ = std::thread([this, out = out_pipe[0], err = err_pipe[0]] { collect(out, err); });
}

Child::~Child() {
  if (!finished_) finish(std::chrono::milliseconds(0));
}

void Child::collect(int out_fd, int err_fd) {
  pollfd fds[2] = {{out_fd, POLLIN, 0}, {err_fd, POLLIN, 0}};
  std::string* sinks[2] = {&result_.out, &result_.err};
  int open_fds = 2;
  char buffer[4096];
  while (open_fds > 0) {
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      const ssize_t n = read(fds[i].fd, buffer, sizeof buffer);
      if (n > 0) {
        sinks[i]->append(buffer, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
}

void Child::send_signal(int signal) {
  if (pid_ > 0 && !finished_) ::kill(pid_, signal);
}

ChildResult Child::finish(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  bool killed = false;
  for (;;) {
    const pid_t done = waitpid(pid_, &status, WNOHANG);
    if (done == pid_ || (done < 0 && errno != EINTR)) break;
    if (!killed && std::chrono::steady_clock::now() >= deadline) {
      kill(pid_, SIGKILL);  // our own child, by its pid
      killed = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  reader_.join();  // the child is gone: its pipes reach end-of-file
  finished_ = true;
  result_.timed_out = killed;
  result_.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result_;
}

ChildResult run_tool(const std::string& exe, const std::vector<std::string>& args,
                     std::chrono::milliseconds timeout) {
  Child child(exe, args);
  return child.finish(timeout);
}

void expect_usage_errors(const std::string& exe, const std::vector<UsageCase>& cases) {
  for (const auto& c : cases) {
    const auto r = run_tool(exe, c.args);
    EXPECT_EQ(r.status, 2) << c.message << "\n" << r.err;
    EXPECT_THAT(r.err, ::testing::HasSubstr(c.message));
    EXPECT_THAT(r.err, ::testing::HasSubstr("Run with --help"));  // docs/cli.md
    EXPECT_EQ(r.out, "") << c.message;
  }
}

}  // namespace legd::lcm_tools::testing
