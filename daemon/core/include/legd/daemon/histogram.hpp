#pragma once
// LatencyHistogram: a fixed-size log-linear histogram of non-negative durations in
// nanoseconds, for percentiles (p50, p99, p99.9) of periods, wake-up latencies and tick
// durations without storing samples or allocating.
//
// Buckets: exact (1 ns wide) below 64 ns; above, each power of two [2^k, 2^(k+1)) is cut
// into 32 equal buckets, so a percentile is reported with a relative error below 1/32
// (3.2 %). Values from 2^40 ns (18 minutes) up fall in the last bucket; negative values
// count as 0. count, sum, min and max are exact.
//
// Real-time safe: every member function (no allocation, lock or system call; percentile
// walks the 1152 buckets once). About 9 KiB: keep it in the owner's storage made at
// configure time. Not thread-safe: one writer, and readers on the same thread (copy a
// summary into a ring to hand it over).

#include <array>
#include <cstddef>
#include <cstdint>

namespace legd::daemon {

class LatencyHistogram {
 public:
  static constexpr int kSubBits = 5;                // 32 buckets per power of two
  static constexpr std::int64_t kLinearLimit = 64;  // exact below this [ns]
  static constexpr int kMaxExponent = 40;           // 2^40 ns: last bucket's range
  static constexpr std::size_t kBuckets = (kMaxExponent - kSubBits + 1) * (1U << kSubBits);

  /// Adds one sample [ns].
  void record(std::int64_t ns) noexcept;
  /// Forgets every sample.
  void reset() noexcept;

  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }
  [[nodiscard]] std::int64_t min() const noexcept { return count_ ? min_ : 0; }
  [[nodiscard]] std::int64_t max() const noexcept { return count_ ? max_ : 0; }
  [[nodiscard]] double mean() const noexcept {
    return count_ ? static_cast<double>(sum_) / static_cast<double>(count_) : 0.0;
  }
  /// The smallest bucket value v such that at least fraction q (0..1) of the samples are
  /// <= v's bucket, reported as that bucket's upper bound, clamped to [min, max]. 0 when
  /// empty. q <= 0 gives min(), q >= 1 gives max().
  [[nodiscard]] std::int64_t percentile(double q) const noexcept;

  /// Bucket of a value, and the bucket's [lower, upper] values (for tests).
  [[nodiscard]] static std::size_t bucket_of(std::int64_t ns) noexcept;
  [[nodiscard]] static std::int64_t bucket_lower(std::size_t bucket) noexcept;
  [[nodiscard]] static std::int64_t bucket_upper(std::size_t bucket) noexcept;

 private:
  std::array<std::uint64_t, kBuckets> buckets_{};
  std::uint64_t count_ = 0;
  std::int64_t sum_ = 0;
  std::int64_t min_ = 0;
  std::int64_t max_ = 0;
};

}  // namespace legd::daemon
