// Tests of the cart-pole scoring (src/dyadic/sim/swing_up_metrics.*): the angle from upright and the
// time after which the pole stays up. The swing-ups it scores are tested with their controllers
// (tests/control/).
#include "dyadic/sim/swing_up_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace dyadic::sim {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(TimeToUpright, FirstTimeAfterWhichThePoleStaysUp) {
  const double up = 0.5 * kPi, tol = 10.0 * kPi / 180;
  const std::vector<double> t{0.0, 0.1, 0.2, 0.3, 0.4, 0.5};
  EXPECT_EQ(time_to_upright(t, std::vector<double>{-1.5, up, up + 0.3, up + 0.1, up - 0.1, up + 2 * kPi}, tol), 0.3);
  EXPECT_EQ(time_to_upright(t, std::vector<double>{up, up, up, up, up, up + 0.2}, tol), INFINITY);
  EXPECT_EQ(time_to_upright(t, std::vector<double>{up, up, up, up, up, up - 4 * kPi}, tol), 0.0);
  EXPECT_EQ(angle_from_upright(-0.5 * kPi), kPi);
  EXPECT_NEAR(angle_from_upright(0.5 * kPi + 6 * kPi + 0.1), 0.1, 1e-12);
}

}  // namespace
}  // namespace dyadic::sim
