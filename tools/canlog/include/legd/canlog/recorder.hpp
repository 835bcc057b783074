#pragma once
// Recording a program's own CAN traffic in-process: wrap each of its buses in a
// RecordingBus; every frame sent or received through it is stored, with a timestamp and
// the bus, in a Recorder of fixed capacity. Afterwards records() turns them into
// LogRecords for write_log() (candump's format, legd/canlog/log_format.hpp).
//
// Real-time safety: Recorder::add and RecordingBus::send/receive do not allocate (the
// capacity is reserved at construction; frames beyond it are counted in dropped()),
// lock or throw; the default time source reads CLOCK_REALTIME (vDSO, no system call on
// the usual kernels). Construction and records() allocate. One thread.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "legd/canlog/log_format.hpp"
#include "legd/drivers/can_bus.hpp"

namespace legd::canlog {

enum class Direction : std::uint8_t { kSent, kReceived };

struct RecordedFrame {
  std::int64_t time_us = 0;  ///< [us] from the time source
  std::uint16_t bus = 0;     ///< index given to the RecordingBus
  Direction direction = Direction::kSent;
  drivers::CanFrame frame;
};

/// [us] CLOCK_REALTIME: candump's timestamps are wall-clock time.
std::int64_t wall_clock_us() noexcept;

class Recorder {
 public:
  using TimeSource = std::int64_t (*)() noexcept;
  /// Stores at most `capacity` frames. `time_source` gives each frame's time [us].
  explicit Recorder(std::size_t capacity, TimeSource time_source = &wall_clock_us);

  /// Stores one frame (real-time safe); beyond the capacity it is counted, not stored.
  void add(std::size_t bus, Direction direction, const drivers::CanFrame& frame) noexcept;

  [[nodiscard]] std::span<const RecordedFrame> frames() const noexcept { return frames_; }
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_; }
  void clear() noexcept { frames_.clear(); dropped_ = 0; }

  /// The stored frames as log records, interface `interfaces[bus]` (e.g. the config's
  /// bus names, can0..can3). Throws std::out_of_range for a bus without a name.
  [[nodiscard]] std::vector<LogRecord> records(std::span<const std::string> interfaces) const;

 private:
  std::vector<RecordedFrame> frames_;
  std::size_t capacity_;
  TimeSource time_source_;
  std::uint64_t dropped_ = 0;
};

/// A CanBus that forwards to another one and records what passes through it.
class RecordingBus final : public drivers::CanBus {
 public:
  /// `inner` and `recorder` must outlive this object. `bus`: the index stored with each
  /// frame. Frames sent are recorded if the inner bus accepted them, received ones always.
  RecordingBus(drivers::CanBus& inner, Recorder& recorder, std::size_t bus) noexcept
      : inner_(&inner), recorder_(&recorder), bus_(bus) {}

  std::size_t send(std::span<const drivers::CanFrame> frames) noexcept override;
  std::size_t receive(std::span<drivers::CanFrame> out) noexcept override;
  [[nodiscard]] const drivers::BusCounters& counters() const noexcept override {
    return inner_->counters();
  }

 private:
  drivers::CanBus* inner_;
  Recorder* recorder_;
  std::size_t bus_;
};

}  // namespace legd::canlog
