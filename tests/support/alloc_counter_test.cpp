// The allocation counter must see what it exists to catch, or every zero-allocation
// test built on it would pass vacuously.
#include "legd/testing/alloc_counter.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

namespace {

using legd::testing::AllocationCounter;

TEST(AllocationCounter, SeesOperatorNew) {
  AllocationCounter counter;
  auto p = std::make_unique<int>(42);
  EXPECT_EQ(counter.allocations(), 1u);
  p.reset();
  EXPECT_EQ(counter.deallocations(), 1u);
}

TEST(AllocationCounter, SeesStdContainers) {
  AllocationCounter counter;
  std::vector<double> v(100, 1.0);
  std::string s(200, 'x');
  EXPECT_GE(counter.allocations(), 2u);
}

TEST(AllocationCounter, SeesEigenDynamicMatrices) {
  AllocationCounter counter;
  Eigen::MatrixXd a = Eigen::MatrixXd::Random(8, 8);
  Eigen::MatrixXd b = a * a.transpose();  // temporaries are heap-allocated too
  EXPECT_GE(counter.allocations(), 2u);
  EXPECT_GT(b.norm(), 0.0);
}

TEST(AllocationCounter, FixedSizeEigenDoesNotAllocate) {
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Random();
  AllocationCounter counter;
  Eigen::Matrix<double, 6, 6> b = a * a.transpose();
  Eigen::Matrix<double, 6, 1> x = b.ldlt().solve(Eigen::Matrix<double, 6, 1>::Ones());
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_TRUE(x.allFinite());
}

TEST(AllocationCounter, PreallocatedWorkIsZero) {
  std::vector<double> v;
  v.reserve(64);
  AllocationCounter counter;
  for (int i = 0; i < 64; ++i) v.push_back(i);
  EXPECT_EQ(counter.allocations(), 0u);
}

TEST(AllocationCounter, NestedScopesCountIndependently) {
  AllocationCounter outer;
  auto a = std::make_unique<int>(1);
  {
    AllocationCounter inner;
    auto b = std::make_unique<int>(2);
    EXPECT_EQ(inner.allocations(), 1u);
  }
  EXPECT_EQ(outer.allocations(), 2u);
}

}  // namespace
