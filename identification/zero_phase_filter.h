#pragma once
// Zero-phase low-pass filtering of a recorded signal, the preprocessing of inverse-dynamics
// identification (Gautier 1997; the EMPS benchmark's reference pipeline, Janot et al. 2019) and of
// the non-causal reference velocity of a log:
//   - Butterworth and Chebyshev type I low-pass designs of even order, as second-order sections:
//     the analog prototype's poles, scaled to the prewarped cutoff 2 fs tan(π fc / fs), through
//     the bilinear transform s = 2 fs (z − 1)/(z + 1), so that the digital gain at fc is exactly
//     the prototype's at its cutoff (1/√2 for Butterworth, 1/√(1 + ε²) for Chebyshev);
//   - forward-backward filtering (filtfilt): zero phase, the magnitude squared, with the signal
//     extended at both ends by its odd reflection over 3 (order + 1) samples and each pass started
//     in the steady state of its first sample, as MATLAB's and SciPy's filtfilt;
//   - decimation by r after a zero-phase Chebyshev I anti-aliasing filter (order 8, 0.05 dB ripple,
//     cutoff 0.8 × the new Nyquist frequency), as MATLAB's and SciPy's decimate, keeping samples
//     0, r, 2r, ...

#include <vector>

namespace stobench {

/// y = (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²) x.
struct Biquad {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0, a1 = 0.0, a2 = 0.0;
};

/// A filter as biquads in series.
using SecondOrderSections = std::vector<Biquad>;

/// The Butterworth low-pass of even order with cutoff [Hz] at the sampling rate [Hz].
SecondOrderSections butterworth_lowpass(int order, double cutoff, double sampling);

/// The Chebyshev type I low-pass of even order, passband ripple [dB], with cutoff [Hz] (the edge
/// of the ripple band) at the sampling rate [Hz]; its gain at DC is 1/√(1 + ε²), ε² = 10^(ripple/10) − 1.
SecondOrderSections chebyshev1_lowpass(int order, double ripple_db, double cutoff, double sampling);

/// The filter's gain |H(e^{iω})| at frequency [Hz].
double gain_at(const SecondOrderSections& filter, double frequency, double sampling);

/// x filtered forward and backward (zero phase); x needs more than 3 (order + 1) samples.
std::vector<double> filtfilt(const SecondOrderSections& filter, const std::vector<double>& x);

/// Every r-th sample of x, from the first, after the zero-phase anti-aliasing filter.
std::vector<double> decimate(const std::vector<double>& x, int r);

}  // namespace stobench
