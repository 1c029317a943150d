#pragma once
// Sine and cosine of our own for the models' hot paths: the same IEEE-754 double operations on
// every machine, so a study's numbers do not depend on the C library or the CPU it runs on, and
// no branch, so a loop over coordinates (an n-joint model's gravity terms) vectorizes.
//
// glibc's sin and cos give no such guarantee: they are not correctly rounded (within 1 ulp), the
// x86-64 build picks one of several implementations at load time by the CPU's features
// (__sin_fma on a CPU with FMA, __sin_sse2 or __sin_avx otherwise), and their last bit has changed
// between releases (2.28 removed the slow correctly-rounding paths). No compiler vectorizes them
// without -ffast-math.
//
// Method (fdlibm's, Sun Microsystems 1993, as in FreeBSD's msun): |x| is reduced to r = |x| − k π/2,
// |r| ≤ π/4, k the nearest integer to |x| 2/π, with π/2 split into four parts (fdlibm's pio2_1,
// pio2_2, pio2_3 of 33 bits each, so k times each is exact for k < 2^20, and pio2_3t), the
// subtractions done error-free (Knuth's TwoSum), so that r is kept as hi + lo to about 2^-100
// relative; then fdlibm's kernels __kernel_sin and __kernel_cos (degree 13 and 14 polynomials on
// [−π/4, π/4], approximation error below 2^-58) on hi + lo, and the quadrant k mod 4 and the sign
// of x choose the kernel and the sign by bit masks.
//
// Error bound: within 1 ulp of the exact value for |x| ≤ kPortableTrigExactRange = 1.6e6 rad
// (measured ≤ 0.79 ulp against long double on dense grids, tests/estimators/portable_trig_test.cc;
// glibc's is within 1 ulp too). The bench's models use angles of a few turns. Outside that range the
// reduction is no longer exact: the result stays in [−1, 1] and deterministic, with an absolute
// error up to about |x| 2^-52 (the rounding of k π/2); NaN and ±∞ give NaN, sin(±0) = ±0.

#include <bit>
#include <cmath>
#include <cstdint>

namespace stobench {

/// |x| up to which portable_sin and portable_cos are within 1 ulp.
inline constexpr double kPortableTrigExactRange = 1.6e6;

namespace portable_trig_detail {

inline constexpr double kTwoOverPi = 6.36619772367581382433e-01;
inline constexpr double kPio2_1 = 1.57079632673412561417e+00;   // first 33 bits of π/2
inline constexpr double kPio2_2 = 6.07710050630396597660e-11;   // next 33 bits
inline constexpr double kPio2_3 = 2.02226624871116645580e-21;   // next 33 bits
inline constexpr double kPio2_3t = 8.47842766036889956997e-32;  // π/2 − (pio2_1 + pio2_2 + pio2_3)
inline constexpr double kRoundShift = 0x1.8p52;                 // x + 1.5·2^52 − 1.5·2^52 rounds x to an integer

/// r = x − k π/2 as hi + lo, and k (its low bits: the quadrant); x ≥ 0.
struct Reduced {
  double hi, lo;
  std::uint64_t quadrant;
};

[[gnu::always_inline]] inline Reduced reduce(double x) {
  const double shifted = x * kTwoOverPi + kRoundShift;
  const double k = shifted - kRoundShift;
  const std::uint64_t quadrant = std::bit_cast<std::uint64_t>(shifted);  // k in the low mantissa bits
  const double r = x - k * kPio2_1;                                      // exact
  const double p2 = k * kPio2_2, p3 = k * kPio2_3;                       // exact
  const double s1 = r - p2;
  const double b1 = s1 - r;
  const double e1 = (r - (s1 - b1)) - (p2 + b1);  // s1 + e1 = r − p2 exactly
  const double s2 = s1 - p3;
  const double b2 = s2 - s1;
  const double e2 = (s1 - (s2 - b2)) - (p3 + b2);  // s2 + e2 = s1 − p3 exactly
  const double tail = (e1 + e2) - k * kPio2_3t;
  const double hi = s2 + tail;
  return {hi, tail - (hi - s2), quadrant};
}

/// sin(x + y), |x| ≤ π/4, |y| ≤ ulp(x)/2 (fdlibm's __kernel_sin).
[[gnu::always_inline]] inline double kernel_sin(double x, double y) {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03, S3 = -1.98412698298579493134e-04,
                   S4 = 2.75573137070700676789e-06, S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double z = x * x, v = z * x;
  const double r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
  return x - ((z * (0.5 * y - v * r) - y) - v * S1);
}

/// cos(x + y), |x| ≤ π/4, |y| ≤ ulp(x)/2 (FreeBSD's __kernel_cos).
[[gnu::always_inline]] inline double kernel_cos(double x, double y) {
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03, C3 = 2.48015872894767294178e-05,
                   C4 = -2.75573143513906633035e-07, C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double z = x * x, w = z * z;
  const double r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
  const double half_z = 0.5 * z, one_minus = 1.0 - half_z;
  return one_minus + (((1.0 - one_minus) - half_z) + (z * r - x * y));
}

/// a where the low bit of bit is 1, b where it is 0 (a mask, not a branch).
[[gnu::always_inline]] inline double select(std::uint64_t bit, double a, double b) {
  const std::uint64_t mask = std::uint64_t{0} - (bit & 1);
  return std::bit_cast<double>((std::bit_cast<std::uint64_t>(a) & mask) | (std::bit_cast<std::uint64_t>(b) & ~mask));
}

/// v with its sign flipped when the low bit of bit is 1.
[[gnu::always_inline]] inline double flip_sign_if(std::uint64_t bit, double v) {
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(v) ^ ((bit & 1) << 63));
}

[[gnu::always_inline]] inline std::uint64_t sign_bit(double x) { return std::bit_cast<std::uint64_t>(x) >> 63; }

}  // namespace portable_trig_detail

/// sin x and cos x of one argument: one reduction, both kernels.
struct SinCos {
  double sin, cos;
};

/// Always inlined, as is everything it calls: a loop over coordinates vectorizes only with the
/// whole function in its body (g++ keeps it out of line otherwise), and sin and cos of one
/// argument then share the reduction.
[[gnu::always_inline]] inline SinCos portable_sincos(double x) {
  using namespace portable_trig_detail;
  const Reduced r = reduce(std::fabs(x));
  const double s = kernel_sin(r.hi, r.lo), c = kernel_cos(r.hi, r.lo);
  // sin(k π/2 + r) = sin r, cos r, −sin r, −cos r and cos(k π/2 + r) = cos r, −sin r, −cos r,
  // sin r for k mod 4 = 0..3; sin is odd, cos even.
  return {flip_sign_if((r.quadrant >> 1) ^ sign_bit(x), select(r.quadrant, c, s)),
          flip_sign_if((r.quadrant + 1) >> 1, select(r.quadrant, s, c))};
}

[[gnu::always_inline]] inline double portable_sin(double x) { return portable_sincos(x).sin; }
[[gnu::always_inline]] inline double portable_cos(double x) { return portable_sincos(x).cos; }

/// For a model's templates, which run on doubles and on dual numbers (the EKF's Jacobian, Ceres'
/// Jets in the fits): portable_sin and portable_cos on a double, the type's own sin and cos (found
/// by argument-dependent lookup) on anything else.
template <class T>
T portable_sin(const T& x) {
  using std::sin;
  return sin(x);
}

template <class T>
T portable_cos(const T& x) {
  using std::cos;
  return cos(x);
}

}  // namespace stobench
