// Replaying the devices' side of a log (legd/canlog/replayer.hpp).
#include "legd/canlog/replayer.hpp"

#include <algorithm>
#include <stdexcept>

#include "legd/drivers/protocol/ids.hpp"
#include "legd/drivers/protocol/messages.hpp"

namespace legd::canlog {
namespace {

namespace protocol = drivers::protocol;

bool is_sync_id(const drivers::CanFrame& frame) {
  return !frame.error && !frame.extended && frame.id == protocol::kSyncId;
}

bool is_host_frame(const drivers::CanFrame& frame) {
  if (frame.error || frame.extended) return false;
  const auto function = protocol::function_bits(frame.id);
  return function == static_cast<std::uint8_t>(protocol::Function::kSync) ||
         function == static_cast<std::uint8_t>(protocol::Function::kDriveCommand);
}

}  // namespace

ReplayScript make_script(const std::vector<LogRecord>& log) {
  ReplayScript script;
  for (const LogRecord& record : log) {
    auto it = std::find(script.interfaces.begin(), script.interfaces.end(), record.interface);
    std::size_t i = static_cast<std::size_t>(it - script.interfaces.begin());
    if (it == script.interfaces.end()) {
      script.interfaces.push_back(record.interface);
      script.ticks.emplace_back();
    }
    auto& ticks = script.ticks[i];
    const drivers::CanFrame& frame = record.frame;
    if (record.remote) {
      ++script.remote_frames;  // our buses neither send nor take remote frames
    } else if (frame.error) {
      ++script.error_frames;  // a controller's report, not traffic: nothing to send
    } else if (is_sync_id(frame)) {
      ++script.host_frames;
      protocol::Sync sync;
      if (protocol::decode_sync(frame, sync) != protocol::DecodeStatus::kOk) {
        sync.tick = ticks.empty() ? 0 : ticks.back().sync_tick + 1;
      }
      ticks.push_back(ReplayTick{sync.tick, {}});
    } else if (is_host_frame(frame)) {
      ++script.host_frames;
    } else if (ticks.empty()) {
      ++script.frames_before_first_sync;
    } else {
      ticks.back().replies.push_back(frame);
    }
  }
  return script;
}

Replayer::Replayer(ReplayScript script, std::span<drivers::CanBus* const> buses, MatchBy match)
    : script_(std::move(script)), match_(match) {
  if (buses.size() != script_.interfaces.size()) {
    throw std::invalid_argument("canlog::Replayer: " + std::to_string(buses.size()) +
                                " buses for " + std::to_string(script_.interfaces.size()) +
                                " interfaces in the log");
  }
  buses_.resize(buses.size());
  for (std::size_t b = 0; b < buses.size(); ++b) {
    if (buses[b] == nullptr) throw std::invalid_argument("canlog::Replayer: null bus");
    buses_[b].bus = buses[b];
    buses_[b].played.assign(script_.ticks[b].size(), false);
    for (std::size_t t = 0; t < script_.ticks[b].size(); ++t) {
      buses_[b].by_tick.emplace(script_.ticks[b][t].sync_tick, t);
    }
  }
  rx_.resize(64);
}

void Replayer::answer(std::size_t b, std::uint32_t tick) noexcept {
  Bus& bus = buses_[b];
  const auto& ticks = script_.ticks[b];
  std::size_t index = ticks.size();
  if (match_ == MatchBy::kOrder) {
    while (bus.next < ticks.size() && bus.played[bus.next]) ++bus.next;
    if (bus.next < ticks.size()) {
      index = bus.next++;
      if (ticks[index].sync_tick != tick) ++bus.report.tick_mismatches;
    }
  } else {
    const auto [first, last] = bus.by_tick.equal_range(tick);
    for (auto it = first; it != last; ++it) {
      if (!bus.played[it->second] && (index == ticks.size() || it->second < index)) index = it->second;
    }
  }
  if (index == ticks.size()) {
    ++bus.report.extra_syncs;
    return;
  }
  bus.played[index] = true;
  ++bus.report.syncs_answered;
  const auto& replies = ticks[index].replies;
  if (!replies.empty()) bus.report.frames_sent += bus.bus->send(replies);
}

std::size_t Replayer::serve(std::size_t b) noexcept {
  std::size_t answered = 0;
  for (;;) {
    const std::size_t n = buses_[b].bus->receive(rx_);
    for (std::size_t i = 0; i < n; ++i) {
      const drivers::CanFrame& frame = rx_[i];
      if (!is_sync_id(frame)) {
        ++buses_[b].report.host_frames;
        continue;
      }
      protocol::Sync sync;
      if (protocol::decode_sync(frame, sync) != protocol::DecodeStatus::kOk) {
        ++buses_[b].report.bad_syncs;
        continue;
      }
      const std::uint64_t before = buses_[b].report.syncs_answered;
      answer(b, sync.tick);
      answered += buses_[b].report.syncs_answered - before;
    }
    if (n < rx_.size()) return answered;
  }
}

std::size_t Replayer::serve_all() noexcept {
  std::size_t answered = 0;
  for (std::size_t b = 0; b < buses_.size(); ++b) answered += serve(b);
  return answered;
}

ReplayReport Replayer::report() const noexcept {
  ReplayReport total;
  for (const Bus& bus : buses_) {
    total.syncs_answered += bus.report.syncs_answered;
    total.frames_sent += bus.report.frames_sent;
    total.extra_syncs += bus.report.extra_syncs;
    total.tick_mismatches += bus.report.tick_mismatches;
    total.bad_syncs += bus.report.bad_syncs;
    total.host_frames += bus.report.host_frames;
    total.ticks_unplayed += static_cast<std::uint64_t>(
        std::count(bus.played.begin(), bus.played.end(), false));
  }
  return total;
}

bool Replayer::done() const noexcept {
  for (const Bus& bus : buses_) {
    if (std::find(bus.played.begin(), bus.played.end(), false) != bus.played.end()) return false;
  }
  return true;
}

}  // namespace legd::canlog
