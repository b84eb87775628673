// SPDX-License-Identifier: Apache-2.0
// Tests of the dual number types themselves: construction and seeding, arithmetic mixed
// with double and int, comparisons on value parts, the run-time dual's direction counts,
// value_of, and one generic model written once and evaluated on double and dual numbers
// through every calling style (tomp::-qualified, using namespace tomp, ADL).
#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>

#include "ad/test_support.hpp"
#include "tomp/ad.hpp"
#include "tomp/error.hpp"

namespace model_with_using_directive {
// User code in its own namespace, written once for every scalar.
using namespace tomp;  // NOLINT(google-build-using-namespace)
template <class T>
T model(const T& x, const T& y) {
  return x * sin(y) + pow(x, 2) / 3.0 - select(x - 1.0, exp(y), 2 * y) + sqrt(abs(x)) +
         atan2(y, x) + min(x, y) * max(x, 1.0) + log10(hypot(x, y)) + sign(y) - 1;
}
}  // namespace model_with_using_directive

namespace model_with_qualified_calls {
template <class T>
T model(const T& x, const T& y) {
  return x * tomp::sin(y) + tomp::pow(x, 2) / 3.0 - tomp::select(x - 1.0, tomp::exp(y), 2 * y) +
         tomp::sqrt(tomp::abs(x)) + tomp::atan2(y, x) + tomp::min(x, y) * tomp::max(x, 1.0) +
         tomp::log10(tomp::hypot(x, y)) + tomp::sign(y) - 1;
}
}  // namespace model_with_qualified_calls

namespace model_with_std_and_tomp {
// Both using-directives at once: still no ambiguity for double or dual arguments.
using namespace std;   // NOLINT(google-build-using-namespace)
using namespace tomp;  // NOLINT(google-build-using-namespace)
template <class T>
T model(const T& x) {
  return sin(x) + min(x, T(2)) + max(x, 1.0) + abs(x) + pow(x, 2) + sqrt(x) + sign(x) +
         select(x, x, 1.0) + atan2(x, 1.0) + hypot(x, x) + exp(x) + log(x) + log10(x) + tan(x) +
         tanh(x) + cosh(x) + sinh(x) + acos(x / 4) + asin(x / 4) + atan(x) + cos(x);
}
}  // namespace model_with_std_and_tomp

namespace tomp::ad {
namespace {

using testing::kSeedA;
using testing::kSeedB;
using testing::seeded;

static_assert(std::is_trivially_copyable_v<Dual<4>>);
static_assert(std::is_trivially_destructible_v<DynamicDual<>>);
static_assert(is_dual_v<Dual<3>> && is_dual_v<const DynamicDual<8>&> && !is_dual_v<double>);
static_assert(sizeof(Dual<4>) == 5 * sizeof(double));

template <class D>
class DualNumbers : public ::testing::Test {};
TYPED_TEST_SUITE(DualNumbers, testing::DualTypes);

TYPED_TEST(DualNumbers, ConstantsHaveZeroDerivatives) {
  using D = TypeParam;
  const D c = 2.5;
  const D i = 3;  // from int without a cast
  EXPECT_EQ(c.value(), 2.5);
  EXPECT_EQ(i.value(), 3.0);
  EXPECT_EQ(value_of(c), 2.5);
  for (int k = 0; k < D::kMaxDirections; ++k) EXPECT_EQ(c.derivative(k), 0.0);
  const D zero;
  EXPECT_EQ(zero.value(), 0.0);
}

TYPED_TEST(DualNumbers, MixedArithmeticWithDoubleAndInt) {
  using D = TypeParam;
  const D x = seeded<D>(2.0, kSeedA);
  const D r = 3 * x + x * 2.0 - 1 + 4.0 / x - x / 2 + (1.0 - x);
  // d/dx = 3 + 2 - 4/x^2 - 1/2 - 1 at x = 2
  const double slope = 3 + 2 - 4.0 / 4.0 - 0.5 - 1;
  EXPECT_DOUBLE_EQ(r.value(), 6 + 4 - 1 + 2 - 1 + (1 - 2));
  for (int k = 0; k < r.num_directions(); ++k) {
    EXPECT_DOUBLE_EQ(r.derivative(k), slope * kSeedA[static_cast<std::size_t>(k)]);
  }
}

TYPED_TEST(DualNumbers, CompoundAssignmentMatchesBinaryOperators) {
  using D = TypeParam;
  const D a = seeded<D>(1.5, kSeedA);
  const D b = seeded<D>(-0.5, kSeedB);
  D r = a;
  r += b;
  r *= a;
  r -= b;
  r /= b;
  r += 2.0;
  r *= 3.0;
  r -= 1.0;
  r /= 4.0;
  const D expected = ((((a + b) * a - b) / b + 2.0) * 3.0 - 1.0) / 4.0;
  EXPECT_DOUBLE_EQ(r.value(), expected.value());
  for (int k = 0; k < r.num_directions(); ++k) {
    EXPECT_NEAR(r.derivative(k), expected.derivative(k), 1e-14);
  }
  EXPECT_EQ((+a).value(), a.value());
  EXPECT_EQ((-a).derivative(0), -a.derivative(0));
}

TYPED_TEST(DualNumbers, ComparisonsUseTheValuePartOnly) {
  using D = TypeParam;
  const D a = seeded<D>(1.0, kSeedA);
  const D b = seeded<D>(1.0, kSeedB);
  const D c = seeded<D>(2.0, kSeedA);
  EXPECT_TRUE(a == b);  // same value, different derivatives
  EXPECT_FALSE(a != b);
  EXPECT_TRUE(a < c && a <= c && c > a && c >= a && a != c);
  EXPECT_TRUE(a == 1.0 && 1.0 == a && a != 2 && 2 != a);
  EXPECT_TRUE(a < 2.0 && 0.5 < a && a <= 1 && 1 <= a && c > 1.5 && 3 > c && c >= 2 && 2 >= c);
  const D nan = D(std::nan(""));
  EXPECT_FALSE(nan < a || nan > a || nan == a || nan <= 0.0 || nan >= 0.0);
}

TYPED_TEST(DualNumbers, ModelWrittenOnceRunsOnDoubleAndDual) {
  using D = TypeParam;
  const double x0 = 1.7;
  const double y0 = 0.4;
  const D x = seeded<D>(x0, kSeedA);
  const D y = seeded<D>(y0, kSeedB);
  const D r1 = model_with_using_directive::model(x, y);
  const D r2 = model_with_qualified_calls::model(x, y);
  const double v = model_with_using_directive::model(x0, y0);
  EXPECT_DOUBLE_EQ(model_with_qualified_calls::model(x0, y0), v);
  EXPECT_EQ(r1.value(), v);  // bitwise the double evaluation
  EXPECT_EQ(r2.value(), v);
  // Derivative along direction 0 against a central difference of the double model.
  auto along = [&](double t) {
    return model_with_qualified_calls::model(x0 + t * kSeedA[0], y0 + t * kSeedB[0]);
  };
  const double cd = testing::central_difference(along, 0.0);
  EXPECT_NEAR(r1.derivative(0), cd, testing::central_tolerance(v, cd));
  EXPECT_DOUBLE_EQ(r2.derivative(0), r1.derivative(0));
}

TYPED_TEST(DualNumbers, ModelUnderUsingNamespaceStdAndTomp) {
  using D = TypeParam;
  // x = 1.2 keeps tan's pole at pi/2 far enough for the central difference's error bound.
  const double x0 = 1.2;
  const D r = model_with_std_and_tomp::model(seeded<D>(x0, kSeedA));
  EXPECT_EQ(r.value(), model_with_std_and_tomp::model(x0));
  const double cd =
      testing::central_difference([](double t) { return model_with_std_and_tomp::model(t); }, x0);
  EXPECT_NEAR(r.derivative(0), cd * kSeedA[0], testing::central_tolerance(r.value(), cd));
}

TEST(Dual, VariableSeedsOneDirection) {
  const auto x = Dual<3>::variable(0.5, 1);
  EXPECT_EQ(x.value(), 0.5);
  EXPECT_EQ(x.derivative(0), 0.0);
  EXPECT_EQ(x.derivative(1), 1.0);
  EXPECT_EQ(x.derivative(2), 0.0);
  EXPECT_EQ(x.derivatives().size(), 3u);
  EXPECT_EQ(Dual<3>::num_directions(), 3);
  EXPECT_THROW(Dual<3>::variable(0.5, 3), InvalidArgument);
  EXPECT_THROW(Dual<3>::variable(0.5, -1), InvalidArgument);
}

TEST(Dual, SetValueKeepsDerivatives) {
  auto x = Dual<2>::variable(0.5, 1);
  x.set_value(4.0);
  EXPECT_EQ(x.value(), 4.0);
  EXPECT_EQ(x.derivative(1), 1.0);
}

TEST(Dual, SetValueOfKeepsADualsDerivativesAndReplacesADouble) {
  auto x = Dual<3>::variable(2.0, 1);
  set_value_of(x, -5.0);
  EXPECT_EQ(x.value(), -5.0);
  EXPECT_EQ(x.derivative(1), 1.0);
  auto y = DynamicDual<4>::variable(2.0, 0, 2);
  set_value_of(y, 7.0);
  EXPECT_EQ(y.value(), 7.0);
  EXPECT_EQ(y.derivative(0), 1.0);
  double z = 2.0;
  set_value_of(z, 3.0);
  EXPECT_EQ(z, 3.0);
}

TEST(Dual, ChainIsTheExtensionPoint) {
  // A user-defined function: the cube root via chain(), value cbrt(x), slope 1/(3 cbrt(x)^2).
  const auto x = Dual<2>::variable(8.0, 0) + 2.0 * Dual<2>::variable(0.0, 1);
  const double c = std::cbrt(8.0);
  const auto r = Dual<2>::chain(x, c, 1.0 / (3.0 * c * c));
  EXPECT_EQ(r.value(), 2.0);
  EXPECT_DOUBLE_EQ(r.derivative(0), 1.0 / 12.0);
  EXPECT_DOUBLE_EQ(r.derivative(1), 2.0 / 12.0);
}

TEST(DynamicDual, CountsAndSeeding) {
  using D = DynamicDual<8>;
  const D c = 2.0;
  EXPECT_EQ(c.num_directions(), 0);
  EXPECT_EQ(c.derivative(5), 0.0);
  const D x = D::variable(1.5, 2, 5);
  EXPECT_EQ(x.num_directions(), 5);
  EXPECT_EQ(x.derivative(2), 1.0);
  EXPECT_EQ(x.derivative(4), 0.0);
  EXPECT_EQ(x.derivative(7), 0.0);  // beyond the count: zero
  EXPECT_EQ(D::constant(1.0, 3).num_directions(), 3);
  EXPECT_THROW(D::variable(1.0, 5, 5), InvalidArgument);
  EXPECT_THROW(D::variable(1.0, 0, 9), InvalidArgument);
  EXPECT_THROW(D::constant(1.0, -1), InvalidArgument);
}

TEST(DynamicDual, DifferentCountsCombineAsIfPaddedWithZeros) {
  using D = DynamicDual<8>;
  const D x = D::variable(2.0, 1, 2);  // 2 directions
  const D y = D::variable(3.0, 3, 4);  // 4 directions
  for (const D& r : {x * y, y * x, x + y, y + x}) {
    EXPECT_EQ(r.num_directions(), 4);
  }
  const D p = x * y;
  EXPECT_EQ(p.value(), 6.0);
  EXPECT_EQ(p.derivative(0), 0.0);
  EXPECT_EQ(p.derivative(1), 3.0);
  EXPECT_EQ(p.derivative(2), 0.0);
  EXPECT_EQ(p.derivative(3), 2.0);
  D s = x;
  s -= y;
  EXPECT_EQ(s.num_directions(), 4);
  EXPECT_EQ(s.derivative(1), 1.0);
  EXPECT_EQ(s.derivative(3), -1.0);
  D t = y;
  t += x;
  EXPECT_EQ(t.derivative(1), 1.0);
  EXPECT_EQ(t.derivative(3), 1.0);
  // A constant (no directions) mixes with any count.
  const D q = x / D(4.0);
  EXPECT_EQ(q.num_directions(), 2);
  EXPECT_EQ(q.derivative(1), 0.25);
}

TEST(DynamicDual, CopiesCarryTheCount) {
  using D = DynamicDual<4>;
  const D x = D::variable(1.0, 1, 3);
  D y = D::variable(5.0, 0, 4);
  y = x;
  EXPECT_EQ(y.num_directions(), 3);
  EXPECT_EQ(y.derivative(0), 0.0);
  EXPECT_EQ(y.derivative(1), 1.0);
  const D z(x);
  EXPECT_EQ(z.num_directions(), 3);
  EXPECT_EQ(z.derivative(1), 1.0);
}

TEST(ScalarFunctions, DoubleVersionsLiveInNamespaceTomp) {
  EXPECT_EQ(tomp::sign(-3.0), -1.0);
  EXPECT_EQ(tomp::sign(2.0), 1.0);
  EXPECT_EQ(tomp::sign(0.0), 0.0);
  EXPECT_EQ(tomp::sign(-0.0), 0.0);
  EXPECT_TRUE(std::isnan(tomp::sign(std::nan(""))));
  EXPECT_EQ(tomp::select(1.0, 2.0, 3.0), 2.0);
  EXPECT_EQ(tomp::select(0.0, 2.0, 3.0), 3.0);
  EXPECT_EQ(tomp::select(std::nan(""), 2.0, 3.0), 3.0);
  EXPECT_EQ(tomp::min(1.0, 2.0), 1.0);
  EXPECT_EQ(tomp::max(1.0, 2.0), 2.0);
  EXPECT_TRUE(std::isnan(tomp::min(std::nan(""), 1.0)));
  EXPECT_TRUE(std::isnan(tomp::min(1.0, std::nan(""))));
  EXPECT_TRUE(std::isnan(tomp::max(std::nan(""), 1.0)));
  EXPECT_TRUE(std::isnan(tomp::max(1.0, std::nan(""))));
  EXPECT_EQ(tomp::sin(0.5), std::sin(0.5));
  EXPECT_EQ(tomp::pow(2.0, 3), 8.0);
  EXPECT_EQ(tomp::ad::value_of(1.25), 1.25);
}

}  // namespace
}  // namespace tomp::ad
