#pragma once
// LogLimiter: at most `burst` log lines per source in each window of `window`; the rest
// are counted, and the first line allowed after them says how many were left out
// ("N similar messages suppressed"). A flood of bad LCM messages then costs a few lines
// a second, not one line per message.
//
// Not real-time safe (a map of sources); one thread (the telemetry thread's event log).
#include <chrono>
#include <cstdint>
#include <map>
#include <string>

namespace legd::daemon {

class LogLimiter {
 public:
  using Clock = std::chrono::steady_clock;
  explicit LogLimiter(int burst = 5, std::chrono::milliseconds window = std::chrono::milliseconds(1000))
      : burst_(burst), window_(window) {}

  /// Whether a line of `source` may be logged at `now`. When it may and lines were
  /// suppressed before it, `suppressed` is their count (else 0).
  bool allow(const std::string& source, Clock::time_point now, std::uint64_t& suppressed) {
    Slot& s = slots_[source];
    suppressed = 0;
    if (now - s.start >= window_) {
      s.start = now;
      s.count = 0;
    }
    if (s.count < burst_) {
      ++s.count;
      suppressed = s.suppressed;
      s.suppressed = 0;
      return true;
    }
    ++s.suppressed;
    ++total_suppressed_;
    return false;
  }
  /// Sources whose suppressed lines were not reported yet, with their counts (for a
  /// final report); clears them.
  template <class F>
  void flush(F&& report) {
    for (auto& [source, s] : slots_) {
      if (s.suppressed != 0) report(source, s.suppressed);
      s.suppressed = 0;
    }
  }
  [[nodiscard]] std::uint64_t total_suppressed() const noexcept { return total_suppressed_; }

 private:
  struct Slot {
    Clock::time_point start{};
    int count = 0;
    std::uint64_t suppressed = 0;
  };
  int burst_;
  Clock::duration window_;
  std::map<std::string, Slot> slots_;
  std::uint64_t total_suppressed_ = 0;
};

}  // namespace legd::daemon
