#pragma once
// The drive-side freshness rule for commands (docs/can-protocol.md, "Freshness").
//
// The host increments DriveCommand::counter (8 bits, wrapping) for every command it
// sends to a drive. A drive applies a command only if its counter is newer than the
// last one it applied: the forward distance (counter - last) mod 256 is 1..127. A
// distance of 0 is a repeat, 128..255 is older (a delayed or replayed frame). With no
// last counter (after power-up, or after its watchdog tripped) any counter is accepted.
//
// Real-time safe: constexpr, no allocation.

#include <cstdint>

namespace legd::drivers::protocol {

/// The largest forward distance (mod 256) still counted as newer.
inline constexpr std::uint8_t kMaxCounterStep = 127;

/// True if `counter` is newer than `last` modulo 256: (counter - last) mod 256 in 1..127.
[[nodiscard]] constexpr bool is_newer_counter(std::uint8_t counter, std::uint8_t last) noexcept {
  const auto step = static_cast<std::uint8_t>(counter - last);
  return step >= 1 && step <= kMaxCounterStep;
}

/// A drive's memory of the last command counter it applied.
class CommandFreshness {
 public:
  /// True if a command with `counter` is fresh; if so, it becomes the last one.
  constexpr bool accept(std::uint8_t counter) noexcept {
    if (has_last_ && !is_newer_counter(counter, last_)) return false;
    has_last_ = true;
    last_ = counter;
    return true;
  }
  /// Forgets the last counter: the next command is accepted whatever its counter.
  constexpr void reset() noexcept { has_last_ = false; }
  [[nodiscard]] constexpr bool has_last() const noexcept { return has_last_; }
  [[nodiscard]] constexpr std::uint8_t last() const noexcept { return last_; }

 private:
  bool has_last_ = false;
  std::uint8_t last_ = 0;
};

}  // namespace legd::drivers::protocol
