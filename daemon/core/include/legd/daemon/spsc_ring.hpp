#pragma once
// SpscRing: a fixed-capacity, lock-free single-producer/single-consumer ring, the only
// way the daemon's threads hand data to each other (telemetry and events out of the
// real-time tick, validated LCM requests into it).
//
// Real-time safe: try_push, try_pop, size, dropped and capacity never allocate, lock,
// log, throw or make a system call. The storage is a member array (no heap at all), so
// a ring is as big as Capacity * sizeof(T) plus two cache lines; put big rings in
// static or heap storage made at configure time, not on the real-time stack.
//
// Rules: exactly one thread calls try_push (the producer) and exactly one thread calls
// try_pop (the consumer), for the whole life of the ring. A full ring refuses the push
// and counts it (dropped()); the producer never waits. T must be trivially copyable
// (elements are copied in and out by value, nothing is ever constructed or destroyed).
//
// Memory ordering: the producer writes the slot, then publishes it with a release store
// of head_; the consumer's acquire load of head_ makes the slot visible before it reads
// it, and the consumer releases the slot with a release store of tail_, which the
// producer acquires before it reuses the slot. Each index lives on its own cache line,
// and each side keeps a cached copy of the other's index so that it touches the other
// side's line only when the cached value says the ring is full (or empty).

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <new>
#include <type_traits>

namespace legd::daemon {

template <class T, std::size_t Capacity>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>, "SpscRing elements must be trivially copyable");
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0,
                "SpscRing capacity must be a power of two (>= 2)");
  static_assert(std::atomic<std::size_t>::is_always_lock_free, "needs lock-free indices");
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "needs a lock-free counter");

 public:
  using value_type = T;
  static constexpr std::size_t kCapacity = Capacity;

  SpscRing() = default;
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  /// Producer only. Copies `value` in; false (and dropped() + 1) if the ring is full.
  /// Real-time safe.
  bool try_push(const T& value) noexcept {
    const std::size_t head = head_.value.load(std::memory_order_relaxed);
    if (head - producer_tail_cache_ == Capacity) {
      producer_tail_cache_ = tail_.value.load(std::memory_order_acquire);
      if (head - producer_tail_cache_ == Capacity) {
        dropped_.fetch_add(1, std::memory_order_relaxed);
        return false;
      }
    }
    slots_[head & kMask] = value;
    head_.value.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Consumer only. Copies the oldest element into `out`; false if the ring is empty
  /// (`out` untouched). Real-time safe.
  bool try_pop(T& out) noexcept {
    const std::size_t tail = tail_.value.load(std::memory_order_relaxed);
    if (tail == consumer_head_cache_) {
      consumer_head_cache_ = head_.value.load(std::memory_order_acquire);
      if (tail == consumer_head_cache_) {
        return false;
      }
    }
    out = slots_[tail & kMask];
    tail_.value.store(tail + 1, std::memory_order_release);
    return true;
  }

  /// Elements in the ring. Exact from either side when the other is idle; otherwise a
  /// snapshot that may be stale by the other side's in-flight operation. Real-time safe.
  [[nodiscard]] std::size_t size() const noexcept {
    const std::size_t tail = tail_.value.load(std::memory_order_acquire);
    const std::size_t head = head_.value.load(std::memory_order_acquire);
    return head - tail;
  }
  [[nodiscard]] bool empty() const noexcept { return size() == 0; }

  /// Pushes refused because the ring was full, since construction. Any thread.
  [[nodiscard]] std::uint64_t dropped() const noexcept {
    return dropped_.load(std::memory_order_relaxed);
  }

  [[nodiscard]] static constexpr std::size_t capacity() noexcept { return Capacity; }

 private:
  static constexpr std::size_t kMask = Capacity - 1;
  // 64 bytes: x86-64 and most ARM64 cache lines (std::hardware_destructive_interference_size
  // is not used because GCC warns that its value may differ between compilations).
  static constexpr std::size_t kLine = 64;

  struct alignas(kLine) Index {
    std::atomic<std::size_t> value{0};
  };

  Index head_;  // next slot to write; written by the producer only
  alignas(kLine) std::size_t producer_tail_cache_ = 0;  // producer's copy of tail_
  Index tail_;  // next slot to read; written by the consumer only
  alignas(kLine) std::size_t consumer_head_cache_ = 0;  // consumer's copy of head_
  alignas(kLine) std::atomic<std::uint64_t> dropped_{0};
  alignas(kLine) T slots_[Capacity]{};
};

}  // namespace legd::daemon
