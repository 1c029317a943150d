#include "stobench/estimators/dual_number.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "stobench/estimators/types.h"

namespace stobench {
namespace {

using D = Dual<2>;

// Each rule against its derivative in closed form, at a point where none is special. The
// tolerance is a few ulps: each derivative is one or two roundings of the same closed form.
constexpr double kUlps = 4e-16;

TEST(DualNumber, ElementaryFunctionsCarryTheirDerivatives) {
  const double a = 0.7;
  const D x(a, 0);
  const struct {
    const char* name;
    D value;
    double f, df;
  } cases[] = {
      {"sin", sin(x), std::sin(a), std::cos(a)},
      {"cos", cos(x), std::cos(a), -std::sin(a)},
      {"tanh", tanh(x), std::tanh(a), 1.0 - std::tanh(a) * std::tanh(a)},
      {"exp", exp(x), std::exp(a), std::exp(a)},
      {"log", log(x), std::log(a), 1.0 / a},
      {"sqrt", sqrt(x), std::sqrt(a), 0.5 / std::sqrt(a)},
      {"abs of -x", abs(-x), a, 1.0},  // d|−x|/dx = sign(x)
      {"1/x", 1.0 / x, 1.0 / a, -1.0 / (a * a)},
  };
  for (const auto& c : cases) {
    EXPECT_NEAR(c.value.a, c.f, kUlps * std::abs(c.f)) << c.name;
    EXPECT_NEAR(c.value.v[0], c.df, 2 * kUlps * std::abs(c.df)) << c.name;
    EXPECT_EQ(c.value.v[1], 0.0) << c.name << ": x does not depend on the second input";
  }
}

TEST(DualNumber, ProductAndQuotientRulesInTwoDirections) {
  // f(x, y) = x y / (x + y): ∂f/∂x = y² / (x + y)², ∂f/∂y = x² / (x + y)².
  const double a = 1.5, b = -0.4;
  const D x(a, 0), y(b, 1);
  const D f = x * y / (x + y);
  const double s = (a + b) * (a + b);
  EXPECT_NEAR(f.a, a * b / (a + b), kUlps);
  EXPECT_NEAR(f.v[0], b * b / s, 4 * kUlps);
  EXPECT_NEAR(f.v[1], a * a / s, 4 * kUlps);
  // Mixed with doubles, with no constant dual formed: (3 − x) · 2 / 4 has derivative −1/2.
  const D g = (3.0 - x) * 2.0 / 4.0;
  EXPECT_EQ(g.v[0], -0.5);
  EXPECT_EQ(g.a, (3.0 - a) * 2.0 / 4.0);
}

TEST(DualNumber, EigensCholeskySolveDifferentiatesTheInverse) {
  // x(p) = M(p)⁻¹ b with M = [[2 + p, 0.5], [0.5, 1]]: dx/dp = −M⁻¹ (dM/dp) x, dM/dp = e1 e1ᵀ.
  using D1 = Dual<1>;
  const double p = 0.3;
  Mat<2, D1> m;
  m << D1(2.0 + p, 0), D1(0.5), D1(0.5), D1(1.0);
  const Vec<2, D1> b(D1(1.0), D1(-2.0));
  const Vec<2, D1> x = m.llt().solve(b);
  Eigen::Matrix2d md;
  md << 2.0 + p, 0.5, 0.5, 1.0;
  const Eigen::Vector2d xd = md.llt().solve(Eigen::Vector2d(1.0, -2.0));
  const Eigen::Vector2d dx = -md.inverse() * Eigen::Vector2d(xd[0], 0.0);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(x[i].a, xd[i], 1e-15);
    EXPECT_NEAR(x[i].v[0], dx[i], 1e-14);
  }
}

TEST(DualNumber, ComparisonsLookAtTheValueOnly) {
  const D x(1.0, 0), y(1.0, 1);
  EXPECT_TRUE(x == y);
  EXPECT_FALSE(x < y);
  EXPECT_TRUE(x > 0.5);
  EXPECT_TRUE(isfinite(x));
  EXPECT_FALSE(isfinite(D(1.0, D::Tangent(std::nan(""), 0.0))));
}

}  // namespace
}  // namespace stobench
