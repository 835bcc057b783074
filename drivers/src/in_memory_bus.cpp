// InMemoryCanBus: two ends joined by two fixed-size rings (legd/drivers/in_memory_bus.hpp).
#include "legd/drivers/in_memory_bus.hpp"

#include <cerrno>

#include "legd/drivers/error_frame.hpp"
#include <stdexcept>
#include <vector>

namespace legd::drivers {

struct InMemoryCanBus::Shared {
  struct Ring {
    std::vector<CanFrame> slots;
    std::size_t head = 0;  // oldest frame
    std::size_t size = 0;
    std::uint64_t overflow = 0;  // frames lost because the ring was full, not yet reported
  };
  Ring rings[2];  // rings[i]: frames waiting for end i
  bool fd = true;
};

InMemoryCanBus::InMemoryCanBus() noexcept = default;
InMemoryCanBus::~InMemoryCanBus() = default;
InMemoryCanBus::InMemoryCanBus(InMemoryCanBus&&) noexcept = default;
InMemoryCanBus& InMemoryCanBus::operator=(InMemoryCanBus&&) noexcept = default;

InMemoryCanBus::InMemoryCanBus(std::shared_ptr<Shared> shared, int side) noexcept
    : shared_(std::move(shared)), side_(side) {}

std::pair<InMemoryCanBus, InMemoryCanBus> make_in_memory_bus_pair(
    const InMemoryBusOptions& options) {
  if (options.capacity == 0) throw std::invalid_argument("in-memory CAN bus: capacity 0");
  auto shared = std::make_shared<InMemoryCanBus::Shared>();
  shared->fd = options.fd;
  for (auto& ring : shared->rings) ring.slots.resize(options.capacity);
  return {InMemoryCanBus(shared, 0), InMemoryCanBus(shared, 1)};
}

InMemoryBusSet::InMemoryBusSet(std::size_t count, const InMemoryBusOptions& options) {
  host.reserve(count);
  devices.reserve(count);
  for (std::size_t b = 0; b < count; ++b) {
    auto [h, d] = make_in_memory_bus_pair(options);
    host.push_back(std::move(h));
    devices.push_back(std::move(d));
  }
  for (auto& bus : host) host_ptrs.push_back(&bus);
  for (auto& bus : devices) device_ptrs.push_back(&bus);
}

std::size_t InMemoryCanBus::send(std::span<const CanFrame> frames) noexcept {
  if (!shared_) {
    counters_.tx_errors += frames.empty() ? 0 : 1;
    counters_.tx_dropped += frames.size();
    counters_.tx_last_errno = ENOTCONN;
    return 0;
  }
  if (send_error_ != 0 && !frames.empty()) {
    count_send_failure(counters_, send_error_);
    counters_.tx_dropped += frames.size();
    return 0;
  }
  Shared::Ring& ring = shared_->rings[1 - side_];
  std::size_t sent = 0;
  for (const CanFrame& frame : frames) {
    const FrameError error =
        frame.fd && !shared_->fd ? FrameError::kFdNotEnabled : validate(frame);
    if (error != FrameError::kNone) {
      ++counters_.tx_bad_frames;
      continue;
    }
    ++sent;
    if (ring.size == ring.slots.size()) {
      ++ring.overflow;  // lost on the receiver's queue
      continue;
    }
    ring.slots[(ring.head + ring.size) % ring.slots.size()] = frame;
    ++ring.size;
  }
  counters_.tx_frames += sent;
  return sent;
}

std::size_t InMemoryCanBus::receive(std::span<CanFrame> out) noexcept {
  if (!shared_) return 0;
  Shared::Ring& ring = shared_->rings[side_];
  counters_.rx_overflow += ring.overflow;
  ring.overflow = 0;
  std::size_t n = 0;
  if (has_injected_ && !out.empty()) {
    out[n++] = injected_;
    has_injected_ = false;
    count_error_frame(injected_, counters_);
  }
  while (n < out.size() && ring.size > 0) {
    out[n++] = ring.slots[ring.head];
    ring.head = (ring.head + 1) % ring.slots.size();
    --ring.size;
  }
  counters_.rx_frames += n;
  return n;
}

void InMemoryCanBus::inject_error_frame(const CanFrame& frame) noexcept {
  injected_ = frame;
  injected_.error = true;
  has_injected_ = true;
}

std::size_t InMemoryCanBus::pending() const noexcept {
  return shared_ ? shared_->rings[side_].size : 0;
}

}  // namespace legd::drivers
