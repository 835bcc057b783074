// The soak's fault injection (faults.hpp).
#include "faults.hpp"

#include <algorithm>

#include "legd/drivers/protocol/ids.hpp"
#include "legd/drivers/protocol/messages.hpp"

namespace legd::soak {

namespace proto = drivers::protocol;
using drivers::CanFrame;

namespace {
const FaultKindInfo& info(FaultKind kind) { return kFaultKinds[static_cast<std::size_t>(kind)]; }
}  // namespace

FaultInjector::FaultInjector(std::vector<std::vector<std::uint8_t>> nodes_per_bus, std::uint64_t seed,
                             double rate_scale)
    : rate_scale_(rate_scale), rng_(seed) {
  buses_.resize(nodes_per_bus.size());
  for (std::size_t b = 0; b < buses_.size(); ++b) buses_[b].nodes = std::move(nodes_per_bus[b]);
}

bool FaultInjector::starts(FaultKind kind) {
  return std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < info(kind).rate * rate_scale_;
}

std::uint32_t FaultInjector::length(FaultKind kind) {
  return std::uniform_int_distribution<std::uint32_t>(info(kind).min_ticks, info(kind).max_ticks)(rng_);
}

FaultInjector::Node& FaultInjector::random_node(std::size_t& bus) {
  bus = std::uniform_int_distribution<std::size_t>(0, buses_.size() - 1)(rng_);
  const std::vector<std::uint8_t>& nodes = buses_[bus].nodes;
  return buses_[bus].state[nodes[std::uniform_int_distribution<std::size_t>(0, nodes.size() - 1)(rng_)]];
}

void FaultInjector::plan_tick(std::uint64_t tick) {
  tick_ = tick;
  const auto episode = [&](FaultKind kind, auto&& apply) {
    if (!starts(kind)) return;
    ++episodes_[static_cast<std::size_t>(kind)];
    std::size_t bus = 0;
    Node& n = random_node(bus);
    apply(n, tick + length(kind));
  };
  episode(FaultKind::kReplyDrop, [&](Node& n, std::uint64_t until) { n.drop_until = std::max(n.drop_until, until); });
  episode(FaultKind::kReplySilence, [&](Node& n, std::uint64_t until) { n.silence_until = std::max(n.silence_until, until); });
  episode(FaultKind::kReplyCorrupt, [&](Node& n, std::uint64_t until) { n.corrupt_until = std::max(n.corrupt_until, until); });
  episode(FaultKind::kReplyDelay, [&](Node& n, std::uint64_t until) {
    n.delay_until = std::max(n.delay_until, until);
    n.delay_ticks = std::uniform_int_distribution<std::uint32_t>(1, 15)(rng_);
  });
  episode(FaultKind::kReplyDuplicate, [&](Node& n, std::uint64_t until) { n.duplicate_until = std::max(n.duplicate_until, until); });
  episode(FaultKind::kReplyStale, [&](Node& n, std::uint64_t until) {
    n.stale_until = std::max(n.stale_until, until);
    n.stale_ticks = std::uniform_int_distribution<std::uint32_t>(1, 200)(rng_);
  });
  episode(FaultKind::kCommandDrop, [&](Node& n, std::uint64_t until) {
    n.command_drop_until = std::max(n.command_drop_until, until);
  });
  if (starts(FaultKind::kForeignBurst)) {
    ++episodes_[static_cast<std::size_t>(FaultKind::kForeignBurst)];
    Bus& b = buses_[std::uniform_int_distribution<std::size_t>(0, buses_.size() - 1)(rng_)];
    b.burst = std::uniform_int_distribution<std::uint32_t>(1, 60)(rng_);
  }
  if (starts(FaultKind::kBusFlood)) {
    ++episodes_[static_cast<std::size_t>(FaultKind::kBusFlood)];
    Bus& b = buses_[std::uniform_int_distribution<std::size_t>(0, buses_.size() - 1)(rng_)];
    b.flood_until = std::max(b.flood_until, tick + length(FaultKind::kBusFlood));
  }
}

FaultyBus::FaultyBus(drivers::CanBus& inner, FaultInjector& injector, std::size_t bus)
    : inner_(&inner), injector_(&injector), bus_(bus) {
  history_of_node_.fill(-1);
  const std::vector<std::uint8_t>& nodes = injector.buses_.at(bus).nodes;
  history_.resize(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) history_of_node_[nodes[i]] = static_cast<std::int16_t>(i);
}

std::size_t FaultyBus::send(std::span<const CanFrame> frames) noexcept {
  for (const CanFrame& f : frames) {
    proto::Sync sync;
    if (proto::decode_sync(f, sync) == proto::DecodeStatus::kOk) {
      // A new tick: what the host sends from here on, and the replies to this SYNC.
      tick_ = sync.tick;
      sent_count_ = 0;
      pulled_ = false;
      for (ReplyTruth& t : truth_) t.genuine_seen = t.delivered = false;
    }
    if (sent_count_ < sent_.size()) sent_[sent_count_++] = f;
    const FaultInjector::Node& n = injector_->buses_[bus_].state[proto::node_bits(f.id)];
    if (!f.extended && proto::function_bits(f.id) == static_cast<std::uint8_t>(proto::Function::kDriveCommand) &&
        tick_ < n.command_drop_until) {
      ++injector_->frames_[static_cast<std::size_t>(FaultKind::kCommandDrop)];
      continue;  // lost on the wire: the host counts it as sent
    }
    (void)inner_->send({&f, 1});
  }
  return frames.size();
}

void FaultyBus::enqueue(const CanFrame& f, std::uint64_t genuine_tick) noexcept {
  if (queue_count_ == queue_.size()) {
    ++overflow_;  // as a kernel receive queue: the newest frame is lost
    return;
  }
  queue_[(queue_head_ + queue_count_) % queue_.size()] = {f, genuine_tick};
  ++queue_count_;
}

// Would the host accept `f` as this tick's reply of a device on this bus?
bool FaultyBus::acceptable_now(const CanFrame& f) const noexcept {
  const auto counter = static_cast<std::uint8_t>(tick_ & 0xFFU);
  for (std::uint8_t node : injector_->buses_[bus_].nodes) {
    proto::DriveState d;
    proto::ImuState i;
    if (proto::decode_drive_state(f, node, d) == proto::DecodeStatus::kOk && d.counter == counter) return true;
    if (proto::decode_imu_state(f, node, i) == proto::DecodeStatus::kOk && i.counter == counter) return true;
  }
  return false;
}

bool FaultyBus::foreign_frame(CanFrame& f) noexcept {
  std::mt19937_64& rng = injector_->rng_;
  const auto pick = [&](std::uint64_t lo, std::uint64_t hi) {
    return std::uniform_int_distribution<std::uint64_t>(lo, hi)(rng);
  };
  const std::vector<std::uint8_t>& nodes = injector_->buses_[bus_].nodes;
  f = CanFrame{};
  switch (pick(0, 7)) {
    case 0:  // any 11-bit id, FD, any valid length and bytes
      f.id = static_cast<std::uint32_t>(pick(0, drivers::kCanMaxStandardId));
      f.fd = true;
      f.brs = pick(0, 1) == 1;
      f.len = drivers::kCanFdLengthByDlc[pick(0, 15)];
      break;
    case 1:  // an extended id
      f.id = static_cast<std::uint32_t>(pick(0, drivers::kCanMaxExtendedId));
      f.extended = true;
      f.fd = pick(0, 1) == 1;
      f.len = static_cast<std::uint8_t>(f.fd ? drivers::kCanFdLengthByDlc[pick(0, 15)] : pick(0, 8));
      break;
    case 2:  // a classic frame
      f.id = static_cast<std::uint32_t>(pick(0, drivers::kCanMaxStandardId));
      f.len = static_cast<std::uint8_t>(pick(0, 8));
      break;
    case 3: {  // a well-formed drive reply from a node this bus does not have
      proto::DriveState s;
      s.counter = static_cast<std::uint8_t>(tick_);
      s.position = 0.1 * static_cast<double>(pick(0, 20));
      std::uint8_t node = static_cast<std::uint8_t>(pick(1, 127));
      if (std::find(nodes.begin(), nodes.end(), node) != nodes.end()) node = 127;
      (void)proto::encode_drive_state(s, node, f);
      return !acceptable_now(f);
    }
    case 4: {  // a well-formed command to a node of the bus (another host's?)
      proto::DriveCommand c;
      c.mode = proto::Mode::kDamping;
      c.kd = 1.0;
      (void)proto::encode_drive_command(c, nodes[pick(0, nodes.size() - 1)], f);
      return true;
    }
    case 5: {  // a SYNC
      (void)proto::encode_sync({static_cast<std::uint32_t>(pick(0, 0xFFFFFFFF))}, f);
      return true;
    }
    case 6: {  // a well-formed reply of a node of the bus, for an earlier tick
      // 1..100 ticks old, as a late reply would be. Not "any other counter": a frame with a
      // later tick's counter that waits in the queue behind a flood until that tick comes
      // is, by the protocol, that tick's reply (no device sends one; the soak found it so).
      proto::DriveState s;
      s.counter = static_cast<std::uint8_t>(tick_ - pick(1, 100));
      (void)proto::encode_drive_state(s, nodes[pick(0, nodes.size() - 1)], f);
      return !acceptable_now(f);
    }
    default:  // an error frame (controller state, bus errors) as the kernel reports them
      f.error = true;
      f.id = static_cast<std::uint32_t>(1U << pick(0, 9));
      f.len = 8;
      break;
  }
  for (std::size_t i = 0; i < f.len; ++i) f.data[i] = static_cast<std::uint8_t>(pick(0, 255));
  return !acceptable_now(f);
}

void FaultyBus::foreign(std::uint32_t count, FaultKind kind) noexcept {
  for (std::uint32_t i = 0; i < count; ++i) {
    CanFrame f;
    if (!foreign_frame(f)) continue;  // by chance a valid reply of this tick: not foreign
    enqueue(f, 0);
    ++injector_->frames_[static_cast<std::size_t>(kind)];
  }
}

void FaultyBus::pull() noexcept {
  FaultInjector::Bus& b = injector_->buses_[bus_];
  std::mt19937_64& rng = injector_->rng_;
  const std::uint64_t tick = tick_;
  const auto hit = [&](FaultKind kind) { ++injector_->frames_[static_cast<std::size_t>(kind)]; };

  // Late frames due now, then a flood, ahead of this tick's replies.
  for (std::size_t i = 0; i < delayed_count_;) {
    if (delayed_[i].due <= tick) {
      enqueue(delayed_[i].frame, 0);
      delayed_[i] = delayed_[--delayed_count_];
    } else {
      ++i;
    }
  }
  if (tick < b.flood_until) foreign(std::uniform_int_distribution<std::uint32_t>(150, 400)(rng), FaultKind::kBusFlood);
  const bool burst_first = b.burst > 0 && (rng() & 1U) != 0;
  if (burst_first) {
    foreign(b.burst, FaultKind::kForeignBurst);
    b.burst = 0;
  }

  std::size_t n;
  while ((n = inner_->receive(in_)) > 0) {
    for (std::size_t k = 0; k < n; ++k) {
      const CanFrame& f = in_[k];
      const std::uint8_t node = proto::node_bits(f.id);
      const FaultInjector::Node& st = b.state[node];
      ReplyTruth& truth = truth_[node];
      truth.genuine_seen = true;
      truth.genuine = f;
      const std::int16_t slot = history_of_node_[node];
      if (slot >= 0) history_[static_cast<std::size_t>(slot)][tick % 256] = {tick, f};

      if (tick < st.silence_until) {
        hit(FaultKind::kReplySilence);
        continue;
      }
      if (tick < st.drop_until) {
        hit(FaultKind::kReplyDrop);
        continue;
      }
      if (tick < st.delay_until) {
        hit(FaultKind::kReplyDelay);
        if (delayed_count_ < delayed_.size()) delayed_[delayed_count_++] = {tick + st.delay_ticks, f};
        continue;
      }
      if (tick < st.stale_until && slot >= 0 && tick > st.stale_ticks) {
        const Past& old = history_[static_cast<std::size_t>(slot)][(tick - st.stale_ticks) % 256];
        if (old.tick == tick - st.stale_ticks) {
          hit(FaultKind::kReplyStale);
          enqueue(old.frame, 0);
          continue;
        }
      }
      if (tick < st.corrupt_until) {
        hit(FaultKind::kReplyCorrupt);
        CanFrame c = f;
        switch (rng() % 8) {
          case 0: c.id ^= 1U << (rng() % 11); break;                     // another id
          case 1: c.len = drivers::kCanFdLengthByDlc[(rng() % 15 + drivers::fd_dlc_from_length(c.len) + 1) % 16]; break;
          case 2: c.extended = !c.extended; break;
          default: c.data[rng() % c.len] ^= static_cast<std::uint8_t>(1U << (rng() % 8)); break;  // payload or CRC
        }
        enqueue(c, 0);
        continue;
      }
      enqueue(f, tick);
      if (tick < st.duplicate_until) {
        hit(FaultKind::kReplyDuplicate);
        enqueue(f, tick);
      }
    }
  }
  if (b.burst > 0) {
    foreign(b.burst, FaultKind::kForeignBurst);
    b.burst = 0;
  }
}

std::size_t FaultyBus::receive(std::span<CanFrame> out) noexcept {
  if (!pulled_) {
    pull();
    pulled_ = true;
  }
  std::size_t n = 0;
  while (n < out.size() && queue_count_ > 0) {
    const Entry& e = queue_[queue_head_];
    out[n++] = e.frame;
    if (e.genuine_tick != 0 && e.genuine_tick == tick_) truth_[proto::node_bits(e.frame.id)].delivered = true;
    queue_head_ = (queue_head_ + 1) % queue_.size();
    --queue_count_;
  }
  return n;
}

}  // namespace legd::soak
