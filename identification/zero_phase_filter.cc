#include "identification/zero_phase_filter.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <utility>

#include "stobench/estimators/parameter_checks.h"

namespace stobench {
namespace {

/// The digital sections of an analog low-pass whose prototype (cutoff 1 rad/s) has the poles
/// p of the upper half plane and the gain `gain` at DC, for cutoff [Hz] at sampling [Hz]. Each
/// analog section Ωc²|p|² / (s² − 2 Re p Ωc s + Ωc²|p|²) goes through s = K (z − 1)/(z + 1).
SecondOrderSections bilinear_sections(const std::vector<std::complex<double>>& poles, double gain, double cutoff,
                                      double sampling) {
  const double k = 2.0 * sampling;
  const double omega_c = k * std::tan(std::numbers::pi * cutoff / sampling);  // prewarped
  SecondOrderSections sections;
  for (const std::complex<double>& p : poles) {
    const double a = -2.0 * p.real() * omega_c, b = std::norm(p) * omega_c * omega_c;
    const double a0 = k * k + a * k + b;
    const double g = (sections.empty() ? gain : 1.0) * b / a0;
    sections.push_back({g, 2.0 * g, g, 2.0 * (b - k * k) / a0, (k * k - a * k + b) / a0});
  }
  return sections;
}

void check_design(int order, double cutoff, double sampling, const std::string& what) {
  require(order >= 2 && order % 2 == 0 && order <= 20,
          what + ".order must be even, in [2, 20], got " + std::to_string(order));
  require(std::isfinite(sampling) && sampling > 0.0,
          what + ".sampling must be > 0 Hz, got " + describe_value(sampling));
  require(std::isfinite(cutoff) && cutoff > 0.0 && cutoff < 0.5 * sampling,
          what + ".cutoff must be in (0, sampling / 2) = (0, " + describe_value(0.5 * sampling) + ") Hz, got " +
              describe_value(cutoff));
}

/// The steady state (z1, z2) of a transposed direct-form II section held at input x.
std::pair<double, double> steady_state(const Biquad& s, double x) {
  const double y = x * (s.b0 + s.b1 + s.b2) / (1.0 + s.a1 + s.a2);
  const double z2 = s.b2 * x - s.a2 * y;
  return {s.b1 * x - s.a1 * y + z2, z2};
}

/// x through the sections in place, each started in its steady state for x[0].
void filter_forward(const SecondOrderSections& filter, std::vector<double>& x) {
  for (const Biquad& s : filter) {
    auto [z1, z2] = steady_state(s, x.front());
    for (double& v : x) {
      const double y = s.b0 * v + z1;
      z1 = s.b1 * v - s.a1 * y + z2;
      z2 = s.b2 * v - s.a2 * y;
      v = y;
    }
  }
}

}  // namespace

SecondOrderSections butterworth_lowpass(int order, double cutoff, double sampling) {
  check_design(order, cutoff, sampling, "butterworth");
  std::vector<std::complex<double>> poles;
  for (int k = 0; k < order / 2; ++k) {
    poles.push_back(std::polar(1.0, std::numbers::pi * (2.0 * k + order + 1.0) / (2.0 * order)));
  }
  return bilinear_sections(poles, 1.0, cutoff, sampling);
}

SecondOrderSections chebyshev1_lowpass(int order, double ripple_db, double cutoff, double sampling) {
  check_design(order, cutoff, sampling, "chebyshev1");
  require(std::isfinite(ripple_db) && ripple_db > 0.0,
          "chebyshev1.ripple must be > 0 dB, got " + describe_value(ripple_db));
  const double epsilon = std::sqrt(std::pow(10.0, ripple_db / 10.0) - 1.0);
  const double mu = std::asinh(1.0 / epsilon) / order;
  std::vector<std::complex<double>> poles;
  for (int k = 0; k < order / 2; ++k) {
    const double theta = std::numbers::pi * (2.0 * k + 1.0) / (2.0 * order);
    poles.emplace_back(-std::sinh(mu) * std::sin(theta), std::cosh(mu) * std::cos(theta));
  }
  return bilinear_sections(poles, 1.0 / std::sqrt(1.0 + epsilon * epsilon), cutoff, sampling);
}

double gain_at(const SecondOrderSections& filter, double frequency, double sampling) {
  const std::complex<double> z1 = std::polar(1.0, -2.0 * std::numbers::pi * frequency / sampling);  // z⁻¹
  std::complex<double> h = 1.0;
  for (const Biquad& s : filter) h *= (s.b0 + z1 * (s.b1 + z1 * s.b2)) / (1.0 + z1 * (s.a1 + z1 * s.a2));
  return std::abs(h);
}

std::vector<double> filtfilt(const SecondOrderSections& filter, const std::vector<double>& x) {
  const std::size_t pad = 3 * (2 * filter.size() + 1);
  const std::size_t n = x.size();
  require(n > pad, "filtfilt: the signal has " + std::to_string(n) + " samples; the filter's edges need more than " +
                       std::to_string(pad));
  // The odd reflection about each end: 2 x0 − x[pad..1] before, 2 x_{n−1} − x[n−2..n−1−pad] after.
  std::vector<double> y;
  y.reserve(n + 2 * pad);
  for (std::size_t i = pad; i >= 1; --i) y.push_back(2.0 * x.front() - x[i]);
  y.insert(y.end(), x.begin(), x.end());
  for (std::size_t i = 1; i <= pad; ++i) y.push_back(2.0 * x.back() - x[n - 1 - i]);
  filter_forward(filter, y);
  std::reverse(y.begin(), y.end());
  filter_forward(filter, y);
  std::reverse(y.begin(), y.end());
  return {y.begin() + static_cast<long>(pad), y.end() - static_cast<long>(pad)};
}

std::vector<double> decimate(const std::vector<double>& x, int r) {
  require(r >= 2, "decimate: the factor must be >= 2, got " + std::to_string(r));
  const std::vector<double> smooth = filtfilt(chebyshev1_lowpass(8, 0.05, 0.8 * 0.5 / r, 1.0), x);
  std::vector<double> kept;
  for (std::size_t k = 0; k < smooth.size(); k += static_cast<std::size_t>(r)) kept.push_back(smooth[k]);
  return kept;
}

}  // namespace stobench
