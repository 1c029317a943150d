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
// Method: fdlibm's kernels (Sun Microsystems 1993, as in FreeBSD's msun) after a reduction made
// short for latency: the EKF's RK4 stages each wait for the sine of the state the last one produced,
// so what counts is the length of the chain of dependent operations, not their number.
//   Reduction: |x| = k π/2 + r, |r| ≤ π/4, k the nearest integer to |x| 2/π. π/2 is split into
//   P1 (33 bits) + P2 (16 bits, so that P1 + P2 is the double nearest π/2, a multiple of 2^-49)
//   + P3 (33 bits) + P3t. For k < 2^20 every product k Pi but the last is exact, and
//   t = |x| − k P1 is exact: |x| ≥ 0.5 whenever k ≥ 1, so |x| and k P1 are multiples of 2^-53, and
//   |t| < 1. Then c = k P2 + k P3 is rounded, its error recovered by Fast2Sum (|k P2| ≥ |k P3|),
//   and hi = t − c with its error by Fast2Sum too, exact here although |t| may be below |c|:
//   Dekker's condition is a = M_a 2^e_a, b = M_b 2^e_b with |M_a|, |M_b| < 2^53 and e_a ≥ e_b,
//   and t is a multiple of 2^-53, so of ulp(c); lo gathers the two errors and k P3t. hi is three operations after k, hi
//   + lo is r to about 2^-120 absolute, where the closest double to a multiple of π/2 in the range (29 π/2) is 2^-60.5
//   from it. Kernels: sin r = hi + (hi³ S1 + lo (1 − hi²/2) + hi⁵ Q(hi²)) and cos r = w + ((((1 − w) − hi²/2) − hi lo)
//   + hi⁴ R(hi²)), w = 1 − hi²/2, with fdlibm's coefficients
//   (__kernel_sin, degree 13, and FreeBSD's __kernel_cos, degree 14, approximation error below
//   2^-58 on [−π/4, π/4]); Q and R are evaluated by Estrin's scheme (powers of z = hi² in
//   parallel) rather than Horner's, and the two kernels share z and 1 − z/2.
//   Quadrant: sin x = ±(sin r or cos r) by k mod 4 and the sign of x, chosen by multiplying by
//   coefficients ±1 and +0 built from k's bits (exact; no branch, and no trip through the integer
//   registers on the result's path).
//
// Error bound: within 1 ulp of the exact value for |x| ≤ kPortableTrigExactRange = 1.6e6 rad
// (k < 2^20; measured ≤ 0.81 ulp against long double on dense grids, near every multiple of π/2
// and next to the odd multiples of π/4 where the kernels' corrections are largest,
// tests/estimators/portable_trig_test.cc; glibc's is within 1 ulp too). The bench's models use
// angles of a few turns. Beyond that range the reduction is no longer exact but deterministic:
// up to 1e15 rad (tested) the result is in [−1, 1] with an absolute error up to about |x| 2^-52
// (the rounding of k π/2); beyond about 2^52 rad it means nothing. NaN and ±∞ give NaN,
// sin(±0) = ±0.

#include <bit>
#include <cmath>
#include <cstdint>

namespace stobench {

/// |x| up to which portable_sin and portable_cos are within 1 ulp.
inline constexpr double kPortableTrigExactRange = 1.6e6;

namespace portable_trig_detail {

inline constexpr double kTwoOverPi = 6.36619772367581382433e-01;
inline constexpr double kPio2_1 = 0x1.921fb544p+0;        // the first 33 bits of π/2
inline constexpr double kPio2_2 = 0x1.0b46p-34;           // 16 more: kPio2_1 + kPio2_2 is the double nearest π/2
inline constexpr double kPio2_3 = 0x1.1a626331p-54;       // the next 33 bits
inline constexpr double kPio2_3t = 0x1.1701b839a252p-88;  // π/2 − (kPio2_1 + kPio2_2 + kPio2_3), to 2^-141
inline constexpr double kRoundShift = 0x1.8p52;           // x + 1.5·2^52 − 1.5·2^52 rounds x to an integer

/// r = x − k π/2 as hi + lo, and k (its low bits: the quadrant); x ≥ 0.
struct Reduced {
  double hi, lo;
  std::uint64_t quadrant;
};

[[gnu::always_inline]] inline Reduced reduce(double x) {
  const double shifted = x * kTwoOverPi + kRoundShift;
  const double k = shifted - kRoundShift;
  const std::uint64_t quadrant = std::bit_cast<std::uint64_t>(shifted);  // k in the low mantissa bits
  const double t = x - k * kPio2_1;                                      // exact
  const double p2 = k * kPio2_2, p3 = k * kPio2_3;                       // exact
  const double c = p2 + p3;
  const double c_error = p3 - (c - p2);  // c + c_error = p2 + p3 exactly
  const double hi = t - c;
  const double hi_error = (t - hi) - c;  // hi + hi_error = t − c exactly
  return {hi, hi_error - (c_error + k * kPio2_3t), quadrant};
}

/// r², and 1 − r²/2, which both kernels use.
struct Square {
  double z, one_minus_half_z;
};

[[gnu::always_inline]] inline Square square(double x) {
  const double z = x * x;
  return {z, 1.0 - 0.5 * z};
}

/// sin(x + y), |x| ≤ π/4, y the reduction's small correction, with fdlibm's coefficients of
/// __kernel_sin.
[[gnu::always_inline]] inline double kernel_sin(double x, double y, Square sq) {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03, S3 = -1.98412698298579493134e-04,
                   S4 = 2.75573137070700676789e-06, S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double z = sq.z, z2 = z * z, z4 = z2 * z2;
  const double q = ((S2 + S3 * z) + z2 * (S4 + S5 * z)) + z4 * S6;
  return x + (((z * x) * S1 + y * sq.one_minus_half_z) + (x * z2) * q);
}

/// cos(x + y), |x| ≤ π/4, y the reduction's small correction, with the coefficients of FreeBSD's
/// __kernel_cos.
[[gnu::always_inline]] inline double kernel_cos(double x, double y, Square sq) {
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03, C3 = 2.48015872894767294178e-05,
                   C4 = -2.75573143513906633035e-07, C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double z = sq.z, z2 = z * z, z4 = z2 * z2;
  const double r = (z2 * (C1 + C2 * z) + z4 * (C3 + C4 * z)) + (z4 * z2) * (C5 + C6 * z);
  const double w = sq.one_minus_half_z;
  return w + ((((1.0 - w) - 0.5 * z) - x * y) + r);
}

/// ±1 when the low bit of nonzero is 1 (−1 when the low bit of negative is 1 too), else +0.
[[gnu::always_inline]] inline double unit_or_zero(std::uint64_t nonzero, std::uint64_t negative) {
  const std::uint64_t mask = std::uint64_t{0} - (nonzero & 1);
  return std::bit_cast<double>((std::bit_cast<std::uint64_t>(1.0) | ((negative & 1) << 63)) & mask);
}

[[gnu::always_inline]] inline std::uint64_t sign_bit(double x) { return std::bit_cast<std::uint64_t>(x) >> 63; }

}  // namespace portable_trig_detail

/// sin x and cos x of one argument: one reduction, both kernels.
struct SinCos {
  double sin, cos;
};

namespace portable_trig_detail {

/// sin x and cos x from x's reduction r (x = ±(k π/2 + r)).
[[gnu::always_inline]] inline SinCos sincos_of_reduced(const Reduced& r, double x) {
  const Square sq = square(r.hi);
  const double s = kernel_sin(r.hi, r.lo, sq), c = kernel_cos(r.hi, r.lo, sq);
  // sin(k π/2 + r) = sin r, cos r, −sin r, −cos r and cos(k π/2 + r) = cos r, −sin r, −cos r,
  // sin r for k mod 4 = 0..3; sin is odd, cos even. Of each pair of products one is ±0 and the
  // other the result, so the difference is exact; the zero coefficient is +0 and c > 0, so at
  // k = 0 the sine's difference is s − (+0), which keeps the sign of s = ±0.
  const std::uint64_t k = r.quadrant, sine_negative = (k >> 1) ^ sign_bit(x);
  return {unit_or_zero(~k, sine_negative) * s - unit_or_zero(k, ~sine_negative) * c,
          unit_or_zero(~k, k >> 1) * c - unit_or_zero(k, k >> 1) * s};
}

/// Below this |x|, k = 0 whatever the rounding (0.78 · 2/π < 0.49), and reduce gives
/// hi = |x|, lo = +0, quadrant 0 exactly: t = |x| − 0, c = c_error = 0, hi_error = 0.
inline constexpr double kNoReductionBelow = 0.78;

}  // namespace portable_trig_detail

/// Always inlined, as is everything it calls: a loop over coordinates vectorizes only with the
/// whole function in its body (g++ keeps it out of line otherwise), and sin and cos of one
/// argument then share the reduction.
[[gnu::always_inline]] inline SinCos portable_sincos(double x) {
  using namespace portable_trig_detail;
  return sincos_of_reduced(reduce(std::fabs(x)), x);
}

/// portable_sincos(x), bit for bit, for a scalar chain of dependent calls (the EKF's RK4 stages on
/// dual numbers): a branch skips the reduction where it is the identity (|x| < 0.78), which takes
/// its latency off the chain. Branches stop a loop from vectorizing: loops over coordinates call
/// portable_sincos.
[[gnu::always_inline]] inline SinCos portable_sincos_scalar(double x) {
  using namespace portable_trig_detail;
  const double magnitude = std::fabs(x);
  if (magnitude < kNoReductionBelow) return sincos_of_reduced(Reduced{magnitude, 0.0, 0}, x);
  return sincos_of_reduced(reduce(magnitude), x);
}

[[gnu::always_inline]] inline double portable_sin(double x) { return portable_sincos(x).sin; }
[[gnu::always_inline]] inline double portable_cos(double x) { return portable_sincos(x).cos; }

/// For a model's templates, which run on doubles and on dual numbers (the EKF's Jacobian, Ceres'
/// Jets in the fits): portable_sin and portable_cos on a double, the type's own sin and cos (found
/// by argument-dependent lookup) on anything else. Dual's (dual_number.h) are portable_sincos of
/// the value; Ceres' Jets keep the C library's.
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
