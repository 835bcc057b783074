#pragma once
// Replaying the devices' side of a recorded session: a host program that syncs the
// replayer sees exactly the replies it saw when the log was recorded, byte for byte.
//
// make_script() cuts a log into ticks per interface: each SYNC (id 0x000, standard)
// opens a tick, and every device-side frame after it on the same interface, up to the
// next SYNC, belongs to it. Device side means every frame that is neither a SYNC nor a
// drive command (ids 0x080..0x0FF): drive and IMU replies, and whatever else a device
// put on the bus, malformed replies included, so a recorded fault replays as a fault.
// Frames before an interface's first SYNC are left out (counted), and so are remote
// frames and error frames (counted): the drivers send neither, and an error frame is a
// controller's report of the bus, not traffic one could put back on it.
//
// Replayer::serve() reads what the host sent on one bus and answers every SYNC with the
// frames of the matching recorded tick: the n-th SYNC on that bus gets the n-th recorded
// tick (MatchBy::kOrder, and a SYNC whose tick differs from the recorded one is counted
// as a mismatch), or the recorded tick whose SYNC carried the same tick number
// (MatchBy::kTick). SYNCs with no recorded tick left are counted and get no answer.
//
// Not real-time safe at construction; serve() does not allocate (a fixed receive batch).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "legd/canlog/log_format.hpp"
#include "legd/drivers/can_bus.hpp"

namespace legd::canlog {

struct ReplayTick {
  std::uint32_t sync_tick = 0;           ///< the tick number of the recorded SYNC
  std::vector<drivers::CanFrame> replies;  ///< in recorded order
};

struct ReplayScript {
  std::vector<std::string> interfaces;       ///< in order of first appearance in the log
  std::vector<std::vector<ReplayTick>> ticks;  ///< per interface
  std::size_t frames_before_first_sync = 0;  ///< device frames dropped (no tick yet)
  std::size_t host_frames = 0;               ///< SYNCs and commands in the log
  std::size_t remote_frames = 0;             ///< remote (RTR) frames: not replayed
  std::size_t error_frames = 0;              ///< error frames (a controller's reports): not replayed
};

/// Cuts a log into ticks (see above). A SYNC that does not decode still opens a tick
/// (its tick number is then taken as the previous one + 1).
ReplayScript make_script(const std::vector<LogRecord>& log);

enum class MatchBy : std::uint8_t { kOrder, kTick };

/// What a replay did, per interface and in total.
struct ReplayReport {
  std::uint64_t syncs_answered = 0;   ///< SYNCs answered with a recorded tick
  std::uint64_t frames_sent = 0;      ///< reply frames the buses accepted
  std::uint64_t extra_syncs = 0;      ///< SYNCs beyond the recording (or an unknown tick)
  std::uint64_t tick_mismatches = 0;  ///< kOrder: live SYNC tick != recorded SYNC tick
  std::uint64_t bad_syncs = 0;        ///< SYNC id but the frame does not decode
  std::uint64_t host_frames = 0;      ///< other frames received (commands), ignored
  std::uint64_t ticks_unplayed = 0;   ///< recorded ticks never asked for (see finish())
  [[nodiscard]] bool clean() const noexcept {
    return extra_syncs == 0 && tick_mismatches == 0 && bad_syncs == 0 && ticks_unplayed == 0;
  }
};

class Replayer {
 public:
  /// `buses[i]` carries script.interfaces[i]; they must outlive the replayer.
  /// @throws std::invalid_argument wrong number of buses or a null one.
  Replayer(ReplayScript script, std::span<drivers::CanBus* const> buses,
           MatchBy match = MatchBy::kOrder);

  /// Handles every frame waiting on bus `bus`. @return SYNCs answered.
  std::size_t serve(std::size_t bus) noexcept;
  /// serve() on every bus. @return SYNCs answered.
  std::size_t serve_all() noexcept;

  /// The report so far; ticks_unplayed counts recorded ticks not (yet) asked for.
  [[nodiscard]] ReplayReport report() const noexcept;
  [[nodiscard]] const ReplayReport& report(std::size_t bus) const noexcept { return buses_[bus].report; }
  [[nodiscard]] const ReplayScript& script() const noexcept { return script_; }
  /// True when every recorded tick of every interface has been played.
  [[nodiscard]] bool done() const noexcept;

 private:
  struct Bus {
    drivers::CanBus* bus = nullptr;
    std::size_t next = 0;  // kOrder: the next recorded tick
    std::vector<bool> played;
    std::unordered_multimap<std::uint32_t, std::size_t> by_tick;  // kTick
    ReplayReport report;
  };
  void answer(std::size_t bus, std::uint32_t tick) noexcept;

  ReplayScript script_;
  MatchBy match_;
  std::vector<Bus> buses_;
  std::vector<drivers::CanFrame> rx_;
};

}  // namespace legd::canlog
