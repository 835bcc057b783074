// legd-test-dead-host: the bus as a dead or stopped host leaves it, for
// tests/daemon/vcan/kill_test.sh. Inside user-mode Linux the simulated robot runs in lock
// step (one drive period per new SYNC tick), so a host that sends nothing also stops the
// drives' clock; this helper stands in for the time that goes on: it sends SYNCs of new
// ticks (no commands) on every bus, as the drives' clock would tick, and reads what every
// drive answers.
//
//   legd-test-dead-host CONFIG PREFIX SYNCS WITHIN
//
// Sends SYNCS SYNCs (ticks 4e9 - SYNCS .. 4e9 - 1: never one legd has sent) on PREFIX0..
// and checks, from the replies: every drive reports damping with "watchdog tripped" from
// SYNC WITHIN on at the latest (the watchdog's timeout, in periods, plus the period it
// damps in), and from its first such reply on stays damping or off and tripped (nothing
// but a command can re-arm it, and none comes). Prints per drive the SYNC of its trip and
// FIGURE lines; exit 0 if that held, 1 if not, 2 for bad arguments.
#include <poll.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "legd/config/config.hpp"
#include "legd/drivers/protocol/messages.hpp"
#include "legd/drivers/socket_can_bus.hpp"

namespace {

namespace protocol = legd::drivers::protocol;
using legd::drivers::CanFrame;

struct Drive {
  std::size_t bus = 0;
  std::uint8_t node = 0;
  int tripped_at = -1;  ///< first SYNC (1-based) answered damping/off with the trip bit
  int replies = 0;
  bool broke = false;  ///< active or not tripped again after its trip
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: legd-test-dead-host CONFIG PREFIX SYNCS WITHIN\n");
    return 2;
  }
  const legd::config::Config config = legd::config::load_config(argv[1]);
  const std::string prefix = argv[2];
  const int syncs = std::atoi(argv[3]);
  const int within = std::atoi(argv[4]);
  if (syncs < 1 || within < 1) {
    std::fprintf(stderr, "legd-test-dead-host: SYNCS and WITHIN must be >= 1\n");
    return 2;
  }
  legd::drivers::SocketCanOptions options;
  options.fd = true;
  std::vector<legd::drivers::SocketCanBus> buses(config.can.buses.size());
  for (std::size_t b = 0; b < buses.size(); ++b) buses[b].open(prefix + std::to_string(b), options);
  std::vector<Drive> drives;
  for (const auto& j : config.can.joints) drives.push_back({j.bus, j.node_id});

  constexpr std::uint32_t kLastTick = 4'000'000'000U;
  for (int k = 1; k <= syncs; ++k) {
    protocol::Sync sync{kLastTick - static_cast<std::uint32_t>(syncs) + static_cast<std::uint32_t>(k) - 1};
    CanFrame frame;
    if (protocol::encode_sync(sync, frame) != protocol::EncodeStatus::kOk) return 1;
    for (auto& bus : buses) bus.send({&frame, 1});
    // Every drive's reply to this SYNC (the IMU's too, ignored), or 2 s: the simulated
    // robot answers each SYNC at once, so the wait ends early unless a drive is silent.
    std::vector<bool> answered(drives.size(), false);
    std::size_t left = drives.size();
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (left > 0 && std::chrono::steady_clock::now() < deadline) {
      std::vector<pollfd> fds;
      for (auto& bus : buses) fds.push_back({bus.native_handle(), POLLIN, 0});
      if (::poll(fds.data(), fds.size(), 100) <= 0) continue;
      for (std::size_t b = 0; b < buses.size(); ++b) {
        CanFrame in[64];
        const std::size_t n = buses[b].receive(in);
        for (std::size_t i = 0; i < n; ++i) {
          for (std::size_t d = 0; d < drives.size(); ++d) {
            Drive& drive = drives[d];
            protocol::DriveState state;
            if (drive.bus != b || answered[d] ||
                protocol::decode_drive_state(in[i], drive.node, state) != protocol::DecodeStatus::kOk ||
                state.counter != static_cast<std::uint8_t>(sync.tick)) {
              continue;
            }
            answered[d] = true;
            --left;
            ++drive.replies;
            const bool safe = state.mode == protocol::Mode::kDamping || state.mode == protocol::Mode::kOff;
            const bool tripped = (state.status & protocol::drive_status::kWatchdogTripped) != 0;
            if (drive.tripped_at < 0 && safe && tripped) drive.tripped_at = k;
            else if (drive.tripped_at >= 0 && !(safe && tripped)) drive.broke = true;
          }
        }
      }
    }
  }
  bool ok = true;
  int latest = 0, replies = 0;
  for (std::size_t d = 0; d < drives.size(); ++d) {
    const Drive& drive = drives[d];
    std::printf("drive %zu (bus %zu node %u): %d replies, damping and tripped from SYNC %d%s\n", d, drive.bus,
                drive.node, drive.replies, drive.tripped_at, drive.broke ? ", then NOT (re-armed or active)" : "");
    replies += drive.replies;
    if (drive.tripped_at < 0 || drive.tripped_at > within || drive.broke || drive.replies != syncs) ok = false;
    if (drive.tripped_at > latest) latest = drive.tripped_at;
  }
  std::printf("FIGURE dead_host.syncs %d count\n", syncs);
  std::printf("FIGURE dead_host.replies %d count\n", replies);
  std::printf("FIGURE dead_host.last_drive_tripped_at %d syncs\n", latest);
  if (!ok) {
    std::printf("legd-test-dead-host: FAILED: not every drive damped and tripped by SYNC %d and stayed so\n", within);
    return 1;
  }
  return 0;
}
