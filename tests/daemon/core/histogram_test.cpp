// LatencyHistogram: buckets tile the range, percentiles within the stated resolution.
#include "legd/daemon/histogram.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

namespace legd::daemon {
namespace {

using H = LatencyHistogram;

TEST(LatencyHistogram, BucketsTileTheRangeWithoutGapsOrOverlap) {
  EXPECT_EQ(H::bucket_lower(0), 0);
  for (std::size_t b = 0; b + 1 < H::kBuckets; ++b) {
    ASSERT_EQ(H::bucket_upper(b) + 1, H::bucket_lower(b + 1)) << b;
    ASSERT_EQ(H::bucket_of(H::bucket_lower(b)), b) << b;
    ASSERT_EQ(H::bucket_of(H::bucket_upper(b)), b) << b;
    // Width within 1/32 of the lower bound above the exact range.
    if (H::bucket_lower(b) >= H::kLinearLimit) {
      const double width = static_cast<double>(H::bucket_upper(b) - H::bucket_lower(b) + 1);
      ASSERT_LE(width / static_cast<double>(H::bucket_lower(b)), 1.0 / 32.0 + 1e-12) << b;
    }
  }
  EXPECT_EQ(H::bucket_of(-5), 0u);
  EXPECT_EQ(H::bucket_of(std::int64_t{1} << 50), H::kBuckets - 1);
}

TEST(LatencyHistogram, EmptyAndSingleSample) {
  auto h = std::make_unique<H>();
  EXPECT_EQ(h->count(), 0u);
  EXPECT_EQ(h->percentile(0.5), 0);
  h->record(123'456);
  for (const double q : {0.0, 0.5, 0.99, 0.999, 1.0}) EXPECT_EQ(h->percentile(q), 123'456) << q;
  EXPECT_EQ(h->min(), 123'456);
  EXPECT_EQ(h->max(), 123'456);
  EXPECT_DOUBLE_EQ(h->mean(), 123'456.0);
  h->record(-7);  // counts as 0
  EXPECT_EQ(h->min(), 0);
  h->reset();
  EXPECT_EQ(h->count(), 0u);
  EXPECT_EQ(h->max(), 0);
}

TEST(LatencyHistogram, PercentilesMatchExactOnesWithinResolution) {
  auto h = std::make_unique<H>();
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> dist(std::log(60'000.0), 0.8);  // ~60 us, long tail
  std::vector<std::int64_t> samples;
  double sum = 0;
  for (int k = 0; k < 200'000; ++k) {
    const auto v = static_cast<std::int64_t>(dist(rng));
    samples.push_back(v);
    sum += static_cast<double>(v);
    h->record(v);
  }
  std::sort(samples.begin(), samples.end());
  for (const double q : {0.5, 0.9, 0.99, 0.999}) {
    const auto rank = static_cast<std::size_t>(std::ceil(q * samples.size())) - 1;
    const double exact = static_cast<double>(samples[rank]);
    const double got = static_cast<double>(h->percentile(q));
    EXPECT_GE(got, exact) << q;  // the bucket's upper bound: never optimistic
    EXPECT_LE(got, exact * (1.0 + 1.0 / 32.0) + 1.0) << q;
  }
  EXPECT_EQ(h->min(), samples.front());
  EXPECT_EQ(h->max(), samples.back());
  EXPECT_NEAR(h->mean(), sum / samples.size(), 1e-6 * h->mean());
  EXPECT_EQ(h->percentile(1.0), samples.back());
}

}  // namespace
}  // namespace legd::daemon
