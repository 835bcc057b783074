// LatencyHistogram (histogram.hpp).
#include "legd/daemon/histogram.hpp"

#include <bit>
#include <cmath>

namespace legd::daemon {

std::size_t LatencyHistogram::bucket_of(std::int64_t ns) noexcept {
  if (ns < kLinearLimit) return ns < 0 ? 0 : static_cast<std::size_t>(ns);
  const auto v = static_cast<std::uint64_t>(ns);
  const int msb = 63 - std::countl_zero(v);  // >= 6
  if (msb >= kMaxExponent) return kBuckets - 1;
  const int shift = msb - kSubBits;  // >= 1
  // [2^msb, 2^(msb+1)) -> 32 buckets starting at (shift + 1) * 32.
  return static_cast<std::size_t>(shift + 1) * (1U << kSubBits) +
         static_cast<std::size_t>((v >> shift) - (1U << kSubBits));
}

std::int64_t LatencyHistogram::bucket_lower(std::size_t bucket) noexcept {
  if (bucket < static_cast<std::size_t>(kLinearLimit)) return static_cast<std::int64_t>(bucket);
  const std::size_t shift = bucket / (1U << kSubBits) - 1;
  const std::uint64_t mantissa = bucket % (1U << kSubBits) + (1U << kSubBits);
  return static_cast<std::int64_t>(mantissa << shift);
}

std::int64_t LatencyHistogram::bucket_upper(std::size_t bucket) noexcept {
  if (bucket < static_cast<std::size_t>(kLinearLimit)) return static_cast<std::int64_t>(bucket);
  const std::size_t shift = bucket / (1U << kSubBits) - 1;
  return bucket_lower(bucket) + (std::int64_t{1} << shift) - 1;
}

void LatencyHistogram::record(std::int64_t ns) noexcept {
  if (ns < 0) ns = 0;
  ++buckets_[bucket_of(ns)];
  if (count_ == 0 || ns < min_) min_ = ns;
  if (count_ == 0 || ns > max_) max_ = ns;
  ++count_;
  sum_ += ns;
}

void LatencyHistogram::reset() noexcept {
  buckets_.fill(0);
  count_ = 0;
  sum_ = 0;
  min_ = 0;
  max_ = 0;
}

std::int64_t LatencyHistogram::percentile(double q) const noexcept {
  if (count_ == 0) return 0;
  if (!(q > 0.0)) return min_;
  if (q >= 1.0) return max_;
  // The rank-th smallest sample (1-based), rank = ceil(q * count).
  auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_)));
  if (rank < 1) rank = 1;
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < kBuckets; ++b) {
    seen += buckets_[b];
    if (seen >= rank) {
      std::int64_t v = bucket_upper(b);
      if (v > max_) v = max_;
      if (v < min_) v = min_;
      return v;
    }
  }
  return max_;
}

}  // namespace legd::daemon
