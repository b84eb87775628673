// SPDX-License-Identifier: Apache-2.0
// The comparison with a reference: within, better (feasible only), outside, not converged.
#include "tomp/io/result_context.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tomp::io {
namespace {

constexpr ReferenceValue kReference{.objective = 2.0, .tolerance = 1e-3};

ReferenceVerdict verdict(double objective, bool converged, double violation, bool maximize) {
  return compare_with_reference(objective, converged, violation, 1e-6, maximize, kReference)
      .verdict;
}

TEST(CompareWithReference, WithinOnlyWhenConverged) {
  EXPECT_EQ(verdict(2.0005, true, 0.0, false), ReferenceVerdict::kWithin);
  EXPECT_EQ(verdict(1.9995, true, 0.0, true), ReferenceVerdict::kWithin);
  EXPECT_EQ(verdict(2.0005, false, 0.0, false), ReferenceVerdict::kNotConverged);
  EXPECT_DOUBLE_EQ(compare_with_reference(2.0005, true, 0.0, 1e-6, false, kReference).error,
                   2.0005 - 2.0);
}

TEST(CompareWithReference, BetterMeansFeasibleAndBeyondTheToleranceInTheStatedSense) {
  EXPECT_EQ(verdict(1.9, true, 0.0, false), ReferenceVerdict::kBetter);
  EXPECT_EQ(verdict(1.9, false, 1e-9, false), ReferenceVerdict::kBetter) << "feasible suffices";
  EXPECT_EQ(verdict(1.9, true, 1e-3, false), ReferenceVerdict::kOutside) << "infeasible";
  EXPECT_EQ(verdict(2.1, true, 0.0, true), ReferenceVerdict::kBetter);
  EXPECT_EQ(verdict(2.1, true, 0.0, false), ReferenceVerdict::kOutside);
  EXPECT_EQ(verdict(1.9, true, 0.0, true), ReferenceVerdict::kOutside);
}

TEST(CompareWithReference, NaNNeverPasses) {
  const double nan = std::nan("");
  EXPECT_FALSE(compare_with_reference(nan, true, 0.0, 1e-6, false, kReference).passed());
  EXPECT_FALSE(compare_with_reference(nan, false, nan, 1e-6, false, kReference).passed());
  EXPECT_FALSE(compare_with_reference(1.0, false, nan, 1e-6, false, kReference).passed());
}

TEST(ReferenceVerdict, Names) {
  EXPECT_EQ(to_string(ReferenceVerdict::kWithin), "within");
  EXPECT_EQ(to_string(ReferenceVerdict::kBetter), "better");
  EXPECT_EQ(to_string(ReferenceVerdict::kOutside), "outside");
  EXPECT_EQ(to_string(ReferenceVerdict::kNotConverged), "not_converged");
}

}  // namespace
}  // namespace tomp::io
