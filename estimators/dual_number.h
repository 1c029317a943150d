#pragma once
// Forward-mode automatic differentiation with a dual number x = a + v·ε, ε² = 0, carrying N
// directional derivatives at once (Griewank and Walther, "Evaluating Derivatives", 2nd ed., SIAM
// 2008, §3.1). Evaluating a function on Dual<N> inputs seeded with the unit vectors gives its value
// and its Jacobian exactly, to rounding: f(a + v ε) = f(a) + f'(a) v ε.
//
// The EKF (extended_kalman_filter.h) differentiates its RK4 transition this way through the same
// scalar-templated model code that runs on double, so the observers need nothing but Eigen. The
// models' templates reach these functions by argument-dependent lookup (`using std::sin; sin(x)`).
// Every operation costs one evaluation of the value and one fused pass over the N derivatives:
// the value's derivative is never formed as a separate dual number.

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "stobench/estimators/portable_trig.h"

namespace stobench {

template <int N>
struct Dual {
  using Tangent = Eigen::Matrix<double, N, 1>;

  double a;   ///< the value
  Tangent v;  ///< the derivatives with respect to the N seeded inputs

  /// Uninitialized, as a double is (`Dual<N> x{}` is zero): the matrices of dual numbers that an
  /// evaluation creates are written before they are read, and zeroing them first would cost a
  /// store per derivative for nothing.
  Dual() = default;
  /// A constant: zero derivatives.
  explicit Dual(double value) : a(value), v(Tangent::Zero()) {}
  /// The k-th independent variable: derivative 1 in direction k.
  Dual(double value, int k) : a(value), v(Tangent::Unit(k)) {}
  /// From an Eigen expression of the derivatives, evaluated straight into v (no temporary).
  template <typename Derived>
  Dual(double value, const Eigen::MatrixBase<Derived>& tangent) : a(value), v(tangent) {}

  Dual& operator+=(const Dual& y) { return *this = *this + y; }
  Dual& operator-=(const Dual& y) { return *this = *this - y; }
  Dual& operator*=(const Dual& y) { return *this = *this * y; }
  Dual& operator/=(const Dual& y) { return *this = *this / y; }
  Dual& operator+=(double y) {
    a += y;
    return *this;
  }
  Dual& operator-=(double y) {
    a -= y;
    return *this;
  }
  Dual& operator*=(double y) { return *this = *this * y; }
  Dual& operator/=(double y) { return *this = *this / y; }

  friend Dual operator+(const Dual& x) { return x; }
  friend Dual operator-(const Dual& x) { return Dual(-x.a, -x.v); }
  friend Dual operator+(const Dual& x, const Dual& y) { return Dual(x.a + y.a, x.v + y.v); }
  friend Dual operator-(const Dual& x, const Dual& y) { return Dual(x.a - y.a, x.v - y.v); }
  friend Dual operator*(const Dual& x, const Dual& y) { return Dual(x.a * y.a, x.a * y.v + x.v * y.a); }
  /// (x / y)' = (x' − (x / y) y') / y
  friend Dual operator/(const Dual& x, const Dual& y) {
    const double inverse = 1.0 / y.a;
    const double quotient = x.a * inverse;
    return Dual(quotient, (x.v - quotient * y.v) * inverse);
  }
  friend Dual operator+(const Dual& x, double c) { return Dual(x.a + c, x.v); }
  friend Dual operator+(double c, const Dual& x) { return Dual(c + x.a, x.v); }
  friend Dual operator-(const Dual& x, double c) { return Dual(x.a - c, x.v); }
  friend Dual operator-(double c, const Dual& x) { return Dual(c - x.a, -x.v); }
  friend Dual operator*(const Dual& x, double c) { return Dual(x.a * c, x.v * c); }
  friend Dual operator*(double c, const Dual& x) { return Dual(c * x.a, c * x.v); }
  friend Dual operator/(const Dual& x, double c) {
    const double inverse = 1.0 / c;
    return Dual(x.a * inverse, x.v * inverse);
  }
  friend Dual operator/(double c, const Dual& y) {
    const double quotient = c / y.a;
    return Dual(quotient, y.v * (-quotient / y.a));
  }

  // Comparisons look at the value only (branches of a piecewise function).
  friend bool operator<(const Dual& x, const Dual& y) { return x.a < y.a; }
  friend bool operator>(const Dual& x, const Dual& y) { return x.a > y.a; }
  friend bool operator<=(const Dual& x, const Dual& y) { return x.a <= y.a; }
  friend bool operator>=(const Dual& x, const Dual& y) { return x.a >= y.a; }
  friend bool operator==(const Dual& x, const Dual& y) { return x.a == y.a; }
  friend bool operator!=(const Dual& x, const Dual& y) { return x.a != y.a; }
  friend bool operator<(const Dual& x, double c) { return x.a < c; }
  friend bool operator>(const Dual& x, double c) { return x.a > c; }
  friend bool operator<(double c, const Dual& x) { return c < x.a; }
  friend bool operator>(double c, const Dual& x) { return c > x.a; }

  // The elementary functions, with their derivatives (the chain rule on v).
  friend Dual abs(const Dual& x) { return x.a < 0.0 ? -x : x; }
  friend Dual sqrt(const Dual& x) {
    const double root = std::sqrt(x.a);
    return Dual(root, x.v * (0.5 / root));
  }
  friend Dual exp(const Dual& x) {
    const double e = std::exp(x.a);
    return Dual(e, e * x.v);
  }
  friend Dual log(const Dual& x) { return Dual(std::log(x.a), x.v * (1.0 / x.a)); }
  // The sine of the models' doubles (portable_trig.h, bit for bit), one call for the value and the
  // derivative, so the EKF's estimates do not depend on the C library either; its scalar entry,
  // since the RK4 stages wait for each sine in turn.
  friend Dual sin(const Dual& x) {
    const SinCos sc = portable_sincos_scalar(x.a);
    return Dual(sc.sin, sc.cos * x.v);
  }
  friend Dual cos(const Dual& x) {
    const SinCos sc = portable_sincos_scalar(x.a);
    return Dual(sc.cos, -sc.sin * x.v);
  }
  friend Dual tanh(const Dual& x) {
    const double t = std::tanh(x.a);
    return Dual(t, (1.0 - t * t) * x.v);
  }
  friend bool isfinite(const Dual& x) { return std::isfinite(x.a) && x.v.allFinite(); }
  friend bool isnan(const Dual& x) { return std::isnan(x.a) || x.v.hasNaN(); }
};

}  // namespace stobench

namespace Eigen {

/// Lets Eigen's matrices and decompositions (the two-link arm's LLT of M(q)) hold dual numbers.
template <int N>
struct NumTraits<stobench::Dual<N>> : GenericNumTraits<stobench::Dual<N>> {
  using Real = stobench::Dual<N>;
  using NonInteger = stobench::Dual<N>;
  using Nested = stobench::Dual<N>;
  using Literal = stobench::Dual<N>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = (N + 1) * NumTraits<double>::ReadCost,
    AddCost = (N + 1) * NumTraits<double>::AddCost,
    MulCost = (2 * N + 1) * NumTraits<double>::MulCost,
  };
  static Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static Real dummy_precision() { return Real(NumTraits<double>::dummy_precision()); }
  static Real highest() { return Real(std::numeric_limits<double>::max()); }
  static Real lowest() { return Real(std::numeric_limits<double>::lowest()); }
  static Real infinity() { return Real(std::numeric_limits<double>::infinity()); }
  static Real quiet_NaN() { return Real(std::numeric_limits<double>::quiet_NaN()); }
  static int digits10() { return NumTraits<double>::digits10(); }
};

/// A double times a matrix of dual numbers is a matrix of dual numbers (no conversion of the
/// double to a dual first: that would multiply by a zero tangent).
template <int N, typename BinaryOp>
struct ScalarBinaryOpTraits<stobench::Dual<N>, double, BinaryOp> {
  using ReturnType = stobench::Dual<N>;
};
template <int N, typename BinaryOp>
struct ScalarBinaryOpTraits<double, stobench::Dual<N>, BinaryOp> {
  using ReturnType = stobench::Dual<N>;
};

}  // namespace Eigen
