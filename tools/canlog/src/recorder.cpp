// In-process recording (legd/canlog/recorder.hpp).
#include "legd/canlog/recorder.hpp"

#include <time.h>

#include <stdexcept>

namespace legd::canlog {

std::int64_t wall_clock_us() noexcept {
  timespec now{};
  ::clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000 + now.tv_nsec / 1000;
}

Recorder::Recorder(std::size_t capacity, TimeSource time_source)
    : capacity_(capacity), time_source_(time_source) {
  if (time_source_ == nullptr) throw std::invalid_argument("canlog::Recorder: null time source");
  frames_.reserve(capacity);
}

void Recorder::add(std::size_t bus, Direction direction, const drivers::CanFrame& frame) noexcept {
  if (frames_.size() >= capacity_) {
    ++dropped_;
    return;
  }
  RecordedFrame& r = frames_.emplace_back();  // within the reserved capacity: no allocation
  r.time_us = time_source_();
  r.bus = static_cast<std::uint16_t>(bus);
  r.direction = direction;
  r.frame = frame;
}

std::vector<LogRecord> Recorder::records(std::span<const std::string> interfaces) const {
  std::vector<LogRecord> out;
  out.reserve(frames_.size());
  for (const RecordedFrame& f : frames_) {
    if (f.bus >= interfaces.size()) {
      throw std::out_of_range("canlog::Recorder: no interface name for bus " + std::to_string(f.bus));
    }
    LogRecord& r = out.emplace_back();
    const std::int64_t t = f.time_us < 0 ? 0 : f.time_us;
    r.sec = t / 1'000'000;
    r.usec = static_cast<std::int32_t>(t % 1'000'000);
    r.interface = interfaces[f.bus];
    r.frame = f.frame;
  }
  return out;
}

std::size_t RecordingBus::send(std::span<const drivers::CanFrame> frames) noexcept {
  const std::size_t sent = inner_->send(frames);
  // The contract: invalid frames are skipped, the rest go in order until the queue is
  // full. So the accepted frames are the first `sent` valid ones.
  std::size_t recorded = 0;
  for (const drivers::CanFrame& frame : frames) {
    if (recorded == sent) break;
    if (drivers::validate(frame) != drivers::FrameError::kNone) continue;
    recorder_->add(bus_, Direction::kSent, frame);
    ++recorded;
  }
  return sent;
}

std::size_t RecordingBus::receive(std::span<drivers::CanFrame> out) noexcept {
  const std::size_t n = inner_->receive(out);
  for (std::size_t i = 0; i < n; ++i) recorder_->add(bus_, Direction::kReceived, out[i]);
  return n;
}

}  // namespace legd::canlog
