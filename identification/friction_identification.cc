#include "identification/friction_identification.h"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>
#include <string_view>

#include "stobench/estimators/parameter_checks.h"
#include "stobench/estimators/sign.h"
#include "stobench/plants/coulomb_viscous_friction.h"
#include "stobench/plants/friction_joint.h"
#include "stobench/plants/json_description.h"
#include "stobench/plants/stribeck_friction.h"

namespace stobench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Continuity is a constraint, enforced as a residual this many times heavier than a position
// residual: large enough that the segments form one trajectory, small enough for conditioning.
constexpr double kContinuityWeight = 1e3;
// The Stribeck velocity's starting value, as a fraction of the largest logged speed.
constexpr double kStribeckVelocityStart = 0.1;
// 1.4826 × MAD is the standard deviation for Gaussian residuals (Huber 1981, §5.1).
constexpr double kMadToSigma = 1.4826;
// f+'s residual margin adds this many standard deviations of the reference acceleration's noise.
constexpr double kReferenceNoiseSigmas = 3.0;
// The information matrix (scaled to unit columns) is singular when its smallest eigenvalue is
// below this fraction of its largest: ceres::Covariance's own threshold (min_reciprocal_condition_number).
constexpr double kMinReciprocalCondition = 1e-14;
// A sample this many noise standard deviations from its neighbours' median is a spike (a Gaussian
// sample is that far with probability 6e-7).
constexpr double kSpikeSigmas = 5.0;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

double sum_of_squares(const ResidualStatistics& s) { return s.rms * s.rms * static_cast<double>(s.count); }

ResidualStatistics statistics(const std::vector<double>& r) {
  ResidualStatistics s;
  s.count = static_cast<long>(r.size());
  if (r.empty()) return s;
  std::vector<double> a(r.size());
  double sum2 = 0.0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    a[i] = std::abs(r[i]);
    sum2 += r[i] * r[i];
    s.max_abs = std::max(s.max_abs, a[i]);
  }
  s.rms = std::sqrt(sum2 / r.size());
  s.robust_sigma = kMadToSigma * median(a);
  for (double x : a) s.beyond_3_sigma += x > 3.0 * s.robust_sigma ? 1 : 0;
  return s;
}

/// The quadratic Savitzky–Golay smoother on a uniform grid: the least-squares parabola through
/// samples k−m..k+m, written in the orthogonal basis 1, i, i² − m(m+1)/3, gives
///   v_k = Σ i y_{k+i} / (h Σ i²),   a_k = 2 Σ p2(i) y_{k+i} / (h² Σ p2(i)²).
/// Valid for k in [m, n − m); the ends are left NaN.
struct SavitzkyGolaySums {
  double mean_i2;  ///< m(m+1)/3
  double s1;       ///< Σ i²
  double s2;       ///< Σ p2(i)²
};

SavitzkyGolaySums savitzky_golay_sums(int m) {
  SavitzkyGolaySums s{m * (m + 1) / 3.0, 0.0, 0.0};
  for (int i = -m; i <= m; ++i) {
    s.s1 += i * i;
    s.s2 += (i * i - s.mean_i2) * (i * i - s.mean_i2);
  }
  return s;
}

/// The standard deviation of the smoother's a_k for white position noise of standard deviation
/// sigma: a_k = 2 Σ p2(i) y_{k+i} / (h² Σ p2(i)²) has variance 4 σ² / (h⁴ Σ p2(i)²).
double savitzky_golay_acceleration_noise(double sigma, double h, int m) {
  return 2.0 * sigma / (h * h * std::sqrt(savitzky_golay_sums(m).s2));
}

void savitzky_golay(const std::vector<double>& y, double h, int m, std::vector<double>& v, std::vector<double>& a) {
  const long n = static_cast<long>(y.size());
  v.assign(n, kNaN);
  a.assign(n, kNaN);
  const auto [mean_i2, s1, s2] = savitzky_golay_sums(m);
  for (long k = m; k < n - m; ++k) {
    double num1 = 0.0, num2 = 0.0;
    for (int i = -m; i <= m; ++i) {
      num1 += i * y[k + i];
      num2 += (i * i - mean_i2) * y[k + i];
    }
    v[k] = num1 / (h * s1);
    a[k] = 2.0 * num2 / (h * h * s2);
  }
}

/// The Hampel identifier (Hampel 1974; Pearson 2002): a sample further than 3 robust sigmas
/// (1.4826 × MAD) from the median of its 2m+1 neighbours is replaced by that median. Only the
/// smoother sees the result: one spike would otherwise spread over 2m+1 accelerations.
std::vector<double> hampel_filter(const std::vector<double>& y, int m) {
  const long n = static_cast<long>(y.size());
  std::vector<double> out = y, window, deviation;
  for (long k = m; k < n - m; ++k) {
    window.assign(y.begin() + (k - m), y.begin() + (k + m + 1));
    const double med = median(window);
    deviation.resize(window.size());
    for (std::size_t i = 0; i < window.size(); ++i) deviation[i] = std::abs(window[i] - med);
    if (std::abs(y[k] - med) > 3.0 * kMadToSigma * median(deviation)) out[k] = med;
  }
  return out;
}

/// The standard deviation of white noise on y, from its second differences: y_{k+1} − 2 y_k +
/// y_{k−1} has variance 6 σ² (the motion adds h² q̈, far below the noise of a sampled encoder),
/// estimated robustly (1.4826 × the median absolute difference).
double position_noise(const std::vector<double>& y) {
  std::vector<double> d;
  for (std::size_t k = 1; k + 1 < y.size(); ++k) d.push_back(std::abs(y[k + 1] - 2.0 * y[k] + y[k - 1]));
  return kMadToSigma * median(d) / std::sqrt(6.0);
}

/// Spikes removed for the reference smoother: a sample further than kSpikeSigmas σ (the position
/// noise) from the median of its 5 neighbours is a spike, replaced by the straight line between
/// the nearest samples that are not. A median of 5 follows a monotone motion exactly and ignores
/// up to 2 spikes (the Hampel identifier's threshold, its window's MAD, grows with the motion
/// across the window, about 0.007 rad at 1.4 rad/s over 21 ms, so it keeps a moving joint's
/// spikes); the median itself is one sample's motion off, so it only detects. One 0.02 rad spike
/// left in would move the reference smoother's a_k by 6 rad/s².
std::vector<double> remove_spikes(const std::vector<double>& y, double sigma) {
  const long n = static_cast<long>(y.size());
  std::vector<bool> spike(n, false);
  for (long k = 2; k + 2 < n; ++k) {
    spike[k] = std::abs(y[k] - median({y[k - 2], y[k - 1], y[k], y[k + 1], y[k + 2]})) > kSpikeSigmas * sigma;
  }
  std::vector<double> out = y;
  for (long k = 0; k < n; ++k) {
    if (!spike[k]) continue;
    long before = k, after = k;
    while (before > 0 && spike[before]) --before;
    while (after + 1 < n && spike[after]) ++after;
    out[k] = y[before] + (y[after] - y[before]) * static_cast<double>(k - before) / static_cast<double>(after - before);
  }
  return out;
}

template <class Law>
Law make_law(const IdentificationOptions& o) {
  Law law{};
  if constexpr (requires { law.shape; }) law.shape = o.stribeck_shape;
  return law;
}

/// θ = [friction parameters..., J, G, c].
template <class Law>
struct Layout {
  static constexpr int kFriction = Law::kParameterCount;
  static constexpr int kInertia = kFriction;
  static constexpr int kGravity = kFriction + 1;
  static constexpr int kOffset = kFriction + 2;
  static constexpr int kSize = kFriction + 3;
};

/// The residual of the equation error over samples [begin, end).
template <class Law>
struct EquationErrorCost {
  const Law* law;
  const double* y;
  const double* v;
  const double* a;
  const double* u;
  const double* w;  ///< per-sample square-root weights (IRLS for the robust loss)
  long begin, end;
  SignFunction sgn;

  template <typename T>
  bool operator()(const T* theta, T* r) const {
    using std::sin;
    using L = Layout<Law>;
    const auto friction = law->with_parameters(theta);
    for (long k = begin; k < end; ++k) {
      const T vk(v[k]);
      // J a_k + P(v_k) + G sin y_k + c = (u_{k−1} + u_k)/2 (the held inputs either side of t_k).
      r[k - begin] = T(w[k]) * (theta[L::kInertia] * a[k] + friction.force(vk, sgn) +
                                theta[L::kGravity] * sin(T(y[k])) + theta[L::kOffset] - T(0.5 * (u[k - 1] + u[k])));
    }
    return true;
  }
};

/// One shooting segment: RK4 of J q̈ = u − P_d(q̇) − G sin q − c from its own initial state, with
/// the dry force of the segment's sliding direction d.
template <class Law>
struct SegmentCost {
  const Law* law;
  const double* y;
  const double* u;
  const double* w;  ///< per-sample square-root weights (IRLS for the robust loss)
  long begin, length;
  double h;  ///< the sample interval
  int substeps;
  int direction;

  template <typename T>
  void simulate(const T* x0, const T* theta, T* residuals, T* end_state) const {
    using std::sin;
    using L = Layout<Law>;
    const auto friction = law->with_parameters(theta);
    const T inv_j = T(1.0) / theta[L::kInertia];
    const auto acc = [&](const T& q, const T& v, double uk) {
      return (T(uk) - friction.sliding_force(v, direction) - theta[L::kGravity] * sin(q) - theta[L::kOffset]) * inv_j;
    };
    T q = x0[0], v = x0[1];
    const double dt = h / substeps;
    for (long i = 0; i < length; ++i) {
      residuals[i] = T(w[begin + i]) * (q - T(y[begin + i]));
      const double uk = u[begin + i];  // zero-order hold over [t_k, t_k+1)
      for (int s = 0; s < substeps; ++s) {
        const T a1 = acc(q, v, uk);
        const T v2 = v + T(0.5 * dt) * a1;
        const T a2 = acc(q + T(0.5 * dt) * v, v2, uk);
        const T v3 = v + T(0.5 * dt) * a2;
        const T a3 = acc(q + T(0.5 * dt) * v2, v3, uk);
        const T v4 = v + T(dt) * a3;
        const T a4 = acc(q + T(dt) * v3, v4, uk);
        q = q + T(dt / 6.0) * (v + T(2.0) * v2 + T(2.0) * v3 + v4);
        v = v + T(dt / 6.0) * (a1 + T(2.0) * a2 + T(2.0) * a3 + a4);
      }
    }
    end_state[0] = q;
    end_state[1] = v;
  }

  template <typename T>
  bool operator()(const T* x0, const T* theta, T* r) const {
    T end[2];
    simulate(x0, theta, r, end);
    return true;
  }

  /// With continuity to the next segment's initial state (velocity scaled by the segment's
  /// duration to position units).
  template <typename T>
  bool operator()(const T* x0, const T* x_next, const T* theta, T* r) const {
    T end[2];
    simulate(x0, theta, r, end);
    r[length] = T(kContinuityWeight) * (end[0] - x_next[0]);
    r[length + 1] = T(kContinuityWeight * h * length) * (end[1] - x_next[1]);
    return true;
  }
};

/// The robust loss as iteratively reweighted least squares: a loss on a block of residuals
/// would weigh the block's whole squared norm, but each sample must be weighed on its own, and a
/// segment's residuals share one integration. So the weights sqrt(ρ'(r²)) of Ceres's own loss are
/// frozen for a solve and refreshed from its residuals (Holland and Welsch 1977).
void irls_weights(RobustLoss loss, double scale, const std::vector<double>& r, const std::vector<long>& index,
                  std::vector<double>& w) {
  std::unique_ptr<ceres::LossFunction> rho;
  if (loss == RobustLoss::kHuber) rho = std::make_unique<ceres::HuberLoss>(scale);
  if (loss == RobustLoss::kCauchy) rho = std::make_unique<ceres::CauchyLoss>(scale);
  for (std::size_t i = 0; i < r.size(); ++i) {
    double out[3] = {0.0, 1.0, 0.0};
    if (rho) rho->Evaluate(r[i] * r[i], out);
    w[index[i]] = std::sqrt(out[1]);
  }
}

/// The loss scale from residuals' robust σ: Huber's 1.345 σ and the Cauchy 2.385 σ give 95 %
/// efficiency at Gaussian residuals (Holland and Welsch 1977).
double loss_scale(const IdentificationOptions& o, double robust_sigma, double floor) {
  if (o.loss_scale > 0.0) return o.loss_scale;
  const double c = o.loss == RobustLoss::kCauchy ? 2.385 : 1.345;
  return std::max(c * robust_sigma, floor);
}

/// The loss's score ψ(r) = ρ'(r) and its slope ψ'(r) at a residual r (for ρ(r) = r²/2 without a
/// robust loss: r and 1), of the loss at scale c.
struct Score {
  double psi, slope;
};

Score loss_score(RobustLoss loss, double c, double r) {
  if (loss == RobustLoss::kHuber) return {std::clamp(r, -c, c), std::abs(r) < c ? 1.0 : 0.0};
  if (loss == RobustLoss::kCauchy) {
    const double s = 1.0 + (r / c) * (r / c);
    return {r / s, (2.0 - s) / (s * s)};
  }
  return {r, 1.0};
}

/// Huber's sandwich factor E[ψ(r)²] / E[ψ'(r)]² (the residual variance for plain least squares),
/// so that covariance = factor × (JᵀJ)⁻¹ without the loss (Huber 1981, §7.6).
double variance_factor(const std::vector<double>& r, RobustLoss loss, double c, int dof_removed) {
  double psi2 = 0.0, dpsi = 0.0;
  for (double x : r) {
    const Score s = loss_score(loss, c, x);
    psi2 += s.psi * s.psi;
    dpsi += s.slope;
  }
  const double m = static_cast<double>(r.size());
  const double dof = std::max(1.0, m - dof_removed);
  if (dpsi <= 0.0) return std::numeric_limits<double>::infinity();
  return (psi2 / dof) / ((dpsi / m) * (dpsi / m));
}

/// P(χ²_lags > q) for an even number of degrees of freedom 2m: e^{−q/2} Σ_{i<m} (q/2)^i / i!.
double chi_square_survival_even(double q, int lags) {
  double term = std::exp(-0.5 * q), sum = 0.0;
  for (int i = 0; i < lags / 2; ++i) {
    sum += term;
    term *= 0.5 * q / (i + 1);
  }
  return std::min(1.0, sum);
}

/// The portmanteau test of ResidualWhiteness on residuals r at sample indices `index`: a pair is
/// two residuals whose samples are k apart.
ResidualWhiteness whiteness(const std::vector<double>& r, const std::vector<long>& index) {
  constexpr int kLags = 10;  // even: chi_square_survival_even
  ResidualWhiteness w;
  w.tested = true;
  w.lags = kLags;
  double sum2 = 0.0;
  for (double x : r) sum2 += x * x;
  const double n = static_cast<double>(r.size());
  for (int k = 1; k <= kLags; ++k) {
    double products = 0.0;
    long pairs = 0;
    for (std::size_t i = 0; i + k < r.size(); ++i) {
      if (index[i + k] != index[i] + k) continue;
      products += r[i] * r[i + k];
      ++pairs;
    }
    if (pairs == 0 || sum2 <= 0.0) continue;
    const double rho = products / sum2;
    if (k == 1) w.lag1_autocorrelation = rho;
    const double z = rho * n / std::sqrt(static_cast<double>(pairs));
    w.statistic += z * z;
  }
  w.p_value = chi_square_survival_even(w.statistic, kLags);
  return w;
}

/// One row of a problem's Jacobian for the sandwich: its score, its slope and its cluster.
struct SandwichRow {
  double psi, slope;
  int cluster;
};

/// The clustered sandwich covariance of the last p columns of a problem's Jacobian J (every
/// unknown of the problem its column; the others are nuisance, such as the segments' initial
/// states): the M-estimate moves by δ = −A⁻¹ Σ_i ψ_i J_iᵀ for the scores ψ_i of its rows, with
/// A = Σ_i ψ'_i J_iᵀ J_i, so
///   cov = C/(C−1) Σ_c g_c g_cᵀ,   g_c = Σ_{i in cluster c} ψ_i [A⁻¹ J_iᵀ]_last p
/// (Huber 1967; White 1982; the clusters of Liang and Zeger 1986, with the C/(C−1) of C clusters).
/// Rows of one cluster may be correlated in any way; clusters must be independent. A is sparse
/// (each segment's state meets only its neighbours' and θ), so it is solved by a sparse LDLᵀ,
/// its columns first scaled to unit diagonal; throws when A is singular.
Eigen::MatrixXd clustered_sandwich(const ceres::CRSMatrix& jacobian, const std::vector<SandwichRow>& rows, int clusters,
                                   int p) {
  require(static_cast<int>(rows.size()) == jacobian.num_rows && clusters >= 2 && p <= jacobian.num_cols,
          "identification: the sandwich covariance needs one score per Jacobian row and two clusters or more");
  const Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor>> j(
      jacobian.num_rows, jacobian.num_cols, static_cast<Eigen::Index>(jacobian.values.size()), jacobian.rows.data(),
      jacobian.cols.data(), jacobian.values.data());
  Eigen::VectorXd slope(jacobian.num_rows);
  for (int i = 0; i < jacobian.num_rows; ++i) slope[i] = std::max(0.0, rows[i].slope);
  const Eigen::SparseMatrix<double> a = j.transpose() * slope.asDiagonal() * j;
  Eigen::VectorXd scale = a.diagonal().cwiseSqrt();
  for (Eigen::Index i = 0; i < scale.size(); ++i) scale[i] = scale[i] > 0.0 ? 1.0 / scale[i] : 1.0;
  const Eigen::SparseMatrix<double> scaled = scale.asDiagonal() * a * scale.asDiagonal();
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(scaled);
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(jacobian.num_cols, p);
  for (int c = 0; c < p; ++c) e(jacobian.num_cols - p + c, c) = scale[jacobian.num_cols - p + c];
  require(ldlt.info() == Eigen::Success, "identification: the sandwich covariance's information matrix is singular");
  const Eigen::MatrixXd z = scale.asDiagonal() * ldlt.solve(e);  // A⁻¹'s last p columns
  require(z.allFinite(), "identification: the sandwich covariance's information matrix is singular");
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(p, clusters);
  for (int i = 0; i < jacobian.num_rows; ++i) {
    for (int k = jacobian.rows[i]; k < jacobian.rows[i + 1]; ++k) {
      g.col(rows[i].cluster) += (rows[i].psi * jacobian.values[k]) * z.row(jacobian.cols[k]).transpose();
    }
  }
  return (static_cast<double>(clusters) / (clusters - 1)) * g * g.transpose();
}

/// Each iteration of a solve as FitProgress.
class ProgressCallback : public ceres::IterationCallback {
 public:
  ProgressCallback(const FitProgressReport& report, FitProgress where) : report_(report), where_(std::move(where)) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    where_.iteration = summary.iteration;
    report_(where_);
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const FitProgressReport& report_;
  FitProgress where_;
};

/// where: the joint, law and samples of the solve, for the progress report.
FitStage solve(const std::string& name, ceres::Problem& problem, const IdentificationOptions& o, FitProgress where) {
  where.stage = name;
  ProgressCallback progress(o.progress, std::move(where));
  ceres::Solver::Options so;
  if (o.progress) so.callbacks.push_back(&progress);
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = o.max_iterations;
  so.num_threads = o.threads;
  // Tight enough that noise-free logs give the parameters to ~1e-10 relative.
  so.function_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  const auto start = std::chrono::steady_clock::now();
  ceres::Solve(so, &problem, &summary);
  FitStage stage;
  stage.name = name;
  stage.report = summary.BriefReport();
  stage.termination = summary.message;
  stage.iterations = static_cast<int>(summary.iterations.size()) - 1;
  stage.initial_cost = summary.initial_cost;
  stage.final_cost = summary.final_cost;
  stage.usable = summary.IsSolutionUsable();
  stage.converged = summary.termination_type == ceres::CONVERGENCE;
  stage.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!stage.usable) throw std::runtime_error("identification: " + name + " failed: " + summary.message);
  return stage;
}

template <class Law>
class JointFit {
 public:
  using L = Layout<Law>;

  JointFit(const MotionLog& log, int joint, const IdentificationOptions& o)
      : log_(log), joint_(joint), o_(o), law_(make_law<Law>(o)), y_(log.q[joint]), u_(log.u[joint]) {
    result_.joint = joint;
    const std::vector<double> smoothed = o.loss == RobustLoss::kNone ? y_ : hampel_filter(y_, o.smoother_half_width);
    savitzky_golay(smoothed, log.step, o.smoother_half_width, v_, a_);
    position_noise_ = position_noise(y_);
    savitzky_golay(o.loss == RobustLoss::kNone ? y_ : remove_spikes(y_, position_noise_), log.step,
                   o.reference_half_width, reference_v_, reference_a_);
    if (!log.qdot.empty()) {
      for (long k = 0; k < log.samples(); ++k) v_[k] = reference_v_[k] = log.qdot[joint][k];
    }
    for (long k = o.smoother_half_width; k < log.samples() - o.smoother_half_width; ++k) {
      v_max_ = std::max(v_max_, std::abs(v_[k]));
    }
    require(v_max_ > 0.0, "identification: joint " + std::to_string(joint) + " never moves in the log");
    init_theta();
  }

  JointIdentification run() {
    equation_error();
    if (o_.simulation_error) simulation_error();
    covariance();
    f_plus_and_gains();
    return std::move(result_);
  }

 private:
  void init_theta() {
    double u_rms = 0.0;
    for (double x : u_) u_rms += x * x;
    u_rms = std::sqrt(u_rms / u_.size());
    // Starting values only: the equation error is linear in all but vs and the sign width.
    std::vector<double> p(Law::kParameterCount, 0.1 * u_rms);
    Law start = law_.with_parameters(p.data());
    if constexpr (requires { start.stribeck_velocity; }) start.stribeck_velocity = kStribeckVelocityStart * v_max_;
    start.to_parameters(theta_.data());
    theta_[L::kInertia] = o_.inertia;
    theta_[L::kGravity] = 0.0;
    theta_[L::kOffset] = 0.0;
  }

  void configure_theta(ceres::Problem& problem) {
    double* theta = theta_.data();
    problem.AddParameterBlock(theta, L::kSize);
    std::vector<int> fixed;
    if (!o_.fit_inertia) fixed.push_back(L::kInertia);
    if (!o_.fit_gravity) fixed.push_back(L::kGravity);
    if (!o_.fit_offset) fixed.push_back(L::kOffset);
    if (!fixed.empty()) problem.SetManifold(theta, new ceres::SubsetManifold(L::kSize, fixed));
    for (int i = 0; i < Law::kParameterCount; ++i) {
      problem.SetParameterLowerBound(theta, i, Law::kParameterLowerBounds[i]);
    }
    // J > 0: a tiny fraction of the start keeps 1/J finite inside the shooting cost.
    if (o_.fit_inertia) problem.SetParameterLowerBound(theta, L::kInertia, 1e-9 * o_.inertia);
  }

  int free_parameters() const {
    return Law::kParameterCount + (o_.fit_inertia ? 1 : 0) + (o_.fit_gravity ? 1 : 0) + (o_.fit_offset ? 1 : 0);
  }

  /// This fit at a stage that uses `samples` samples, for the progress report.
  FitProgress where(const std::string& stage, long samples) const {
    return {.joint = joint_, .law = to_string(o_.model), .stage = stage, .iteration = -1, .samples = samples};
  }

  void report(const std::string& stage, long samples) const {
    if (o_.progress) o_.progress(where(stage, samples));
  }

  /// The samples of the stage: every sample the smoother gives (the equation error), or those of
  /// the sliding segments (the shooting fit).
  long stage_samples() const {
    if (segments_.empty()) return log_.samples() - 2L * o_.smoother_half_width;
    long samples = 0;
    for (const Segment& s : segments_) samples += s.length;
    return samples;
  }

  // ---- 1. Equation error ------------------------------------------------------------------

  EquationErrorCost<Law>* equation_cost(long b, long e, const SignFunction& sgn, const std::vector<double>& w) const {
    return new EquationErrorCost<Law>{&law_, y_.data(), v_.data(), a_.data(), u_.data(), w.data(), b, e, sgn};
  }

  /// Unweighted residuals [N m] on the smoother's valid range, and their sample indices.
  std::vector<double> equation_residuals(const SignFunction& sgn, std::vector<long>* index = nullptr) const {
    const long m = o_.smoother_half_width, n = log_.samples();
    const std::vector<double> ones(n, 1.0);
    std::unique_ptr<EquationErrorCost<Law>> cost(equation_cost(m, n - m, sgn, ones));
    std::vector<double> r(n - 2 * m);
    (*cost)(theta_.data(), r.data());
    if (index) {
      index->resize(r.size());
      for (long k = m; k < n - m; ++k) (*index)[k - m] = k;
    }
    return r;
  }

  void add_equation_blocks(ceres::Problem& problem, const SignFunction& sgn, const std::vector<double>& w) {
    constexpr long kChunk = 256;  // residuals per block: few blocks, small Jacobians
    const long m = o_.smoother_half_width, n = log_.samples();
    for (long b = m; b < n - m; b += kChunk) {
      const long e = std::min(b + kChunk, n - m);
      auto* cost = new ceres::AutoDiffCostFunction<EquationErrorCost<Law>, ceres::DYNAMIC, L::kSize>(
          equation_cost(b, e, sgn, w), static_cast<int>(e - b));
      problem.AddResidualBlock(cost, nullptr, theta_.data());
    }
  }

  void equation_error() {
    require(log_.samples() > 2 * o_.smoother_half_width + free_parameters(),
            "identification: the log has " + std::to_string(log_.samples()) +
                " samples, too few for the smoother's window of " + std::to_string(2 * o_.smoother_half_width + 1) +
                " and " + std::to_string(free_parameters()) + " parameters");
    std::vector<double> w(log_.samples(), 1.0);
    const int refinements = o_.loss == RobustLoss::kNone ? 0 : 2;
    for (int s = 0; s < o_.annealing_steps + refinements; ++s) {
      // w = max|v| × 10^{-1.5 - s/2}: wide at first for a smooth start, then sharper; the last
      // width is kept for the reweighting passes of the robust loss.
      const double width = v_max_ * std::pow(10.0, -1.5 - 0.5 * std::min(s, o_.annealing_steps - 1));
      const SignFunction sgn = SignFunction::tanh(width);
      ceres::Problem problem;
      configure_theta(problem);
      add_equation_blocks(problem, sgn, w);
      result_.stages.push_back(
          solve("equation_error, tanh width " + describe_value(width), problem, o_, where("", stage_samples())));
      result_.estimate_stage = result_.stages.size() - 1;
      std::vector<long> index;
      const std::vector<double> r = equation_residuals(sgn, &index);
      result_.equation_residuals = statistics(r);
      ee_scale_ =
          loss_scale(o_, result_.equation_residuals.robust_sigma, 1e-12 * (result_.equation_residuals.rms + 1e-300));
      irls_weights(o_.loss, ee_scale_, r, index, w);
      sign_ = sgn;
    }
  }

  // ---- 2. Simulation error, multiple shooting ---------------------------------------------

  struct Segment {
    long begin, length;
    int direction;
    bool linked;  ///< its end meets the next segment's start
  };

  void find_segments() {
    const long n = log_.samples(), m = o_.smoother_half_width;
    const double margin = o_.sliding_margin * v_max_;
    for (long b = 0; b + 1 < n; b += o_.segment_length) {
      ++result_.segments;
      const long len = std::min<long>(o_.segment_length, n - b);
      // The smoother's ends are NaN: those samples are judged by the nearest valid velocity.
      int dir = 0;
      bool sliding = len >= 2;
      for (long k = b; k <= std::min(b + len, n - 1) && sliding; ++k) {
        const double v = v_[std::clamp(k, m, n - m - 1)];
        const int d = v > margin ? 1 : v < -margin ? -1 : 0;
        if (d == 0 || (dir != 0 && d != dir)) sliding = false;
        dir = d;
      }
      if (!sliding) continue;
      if (!segments_.empty()) {
        segments_.back().linked = o_.link_segments && segments_.back().begin + segments_.back().length == b;
      }
      segments_.push_back({b, len, dir, false});
      states_.push_back({y_[b], v_[std::clamp(b, m, n - m - 1)]});
    }
    result_.sliding_segments = static_cast<long>(segments_.size());
    require(!segments_.empty(), "identification: joint " + std::to_string(joint_) +
                                    " has no sliding segment (|v| > sliding_margin × max|v| throughout); lower "
                                    "sliding_margin or segment_length");
  }

  SegmentCost<Law>* segment_cost(const Segment& seg, const std::vector<double>& w) const {
    return new SegmentCost<Law>{&law_,      y_.data(), u_.data(),   w.data(),     seg.begin,
                                seg.length, log_.step, o_.substeps, seg.direction};
  }

  void build_simulation_problem(ceres::Problem& problem, const std::vector<double>& w) {
    configure_theta(problem);
    for (std::size_t s = 0; s < segments_.size(); ++s) {
      const Segment& seg = segments_[s];
      if (seg.linked) {
        auto* cost = new ceres::AutoDiffCostFunction<SegmentCost<Law>, ceres::DYNAMIC, 2, 2, L::kSize>(
            segment_cost(seg, w), static_cast<int>(seg.length + 2));
        problem.AddResidualBlock(cost, nullptr, states_[s].data(), states_[s + 1].data(), theta_.data());
      } else {
        auto* cost = new ceres::AutoDiffCostFunction<SegmentCost<Law>, ceres::DYNAMIC, 2, L::kSize>(
            segment_cost(seg, w), static_cast<int>(seg.length));
        problem.AddResidualBlock(cost, nullptr, states_[s].data(), theta_.data());
      }
    }
  }

  /// Unweighted position residuals [rad] of the sliding segments, and their sample indices.
  std::vector<double> position_residuals(std::vector<long>& index) {
    std::vector<double> r;
    index.clear();
    result_.simulated_position.assign(log_.samples(), kNaN);
    const std::vector<double> ones(log_.samples(), 1.0);
    for (std::size_t s = 0; s < segments_.size(); ++s) {
      const Segment& seg = segments_[s];
      std::unique_ptr<SegmentCost<Law>> f(segment_cost(seg, ones));
      std::vector<double> rs(seg.length);
      double end[2];
      f->simulate(states_[s].data(), theta_.data(), rs.data(), end);
      for (long i = 0; i < seg.length; ++i) {
        r.push_back(rs[i]);
        index.push_back(seg.begin + i);
        result_.simulated_position[seg.begin + i] = rs[i] + y_[seg.begin + i];
      }
    }
    return r;
  }

  void simulation_error() {
    find_segments();
    if (stribeck_unresolved()) {
      // The smoother cannot resolve a Stribeck dip shorter than its window, and noisy
      // accelerations blur it; the equation error then leaves Fs − Fc or vs where the shooting
      // fit has no gradient for the other. The shooting fit sees the dip, so it starts from the
      // initial guess for these two instead.
      theta_[1] = 0.5 * theta_[0];
      theta_[2] = kStribeckVelocityStart * v_max_;
    }
    const std::vector<std::array<double, 2>> initial_states = states_;
    shooting_passes("");
    if (stribeck_unresolved()) {
      // Noisy accelerations also bias the equation error's J low (errors in the regressor), and
      // from there the shooting fit can slide into the same valley. A second start from the
      // initial guess (J as given); the fit whose position residuals are smaller is kept.
      const std::array<double, L::kSize> first = theta_;
      const std::vector<std::array<double, 2>> first_states = states_;
      const ResidualStatistics first_residuals = result_.position_residuals;
      const double first_scale = sim_scale_;
      const std::size_t first_stage = result_.estimate_stage;
      init_theta();
      states_ = initial_states;
      shooting_passes(", restart from the initial guess");
      const bool restart_kept = result_.position_residuals.robust_sigma < first_residuals.robust_sigma;
      result_.starts = {{"the equation error's estimate", sum_of_squares(first_residuals),
                         std::vector<double>(first.begin(), first.end()), !restart_kept},
                        {"the initial guess", sum_of_squares(result_.position_residuals),
                         std::vector<double>(theta_.begin(), theta_.end()), restart_kept}};
      if (!restart_kept) {
        theta_ = first;
        states_ = first_states;
        result_.position_residuals = first_residuals;
        sim_scale_ = first_scale;
        result_.estimate_stage = first_stage;
      }
    }
  }

  /// A Stribeck dip the fit has not placed: Fs − Fc or vs at its bound, or vs out of the speeds
  /// the sliding segments see (below the sliding margin no segment feels the dip; beyond the
  /// largest speed it is a constant that merges with Fc).
  bool stribeck_unresolved() const {
    if constexpr (requires { law_.stribeck_velocity; }) {
      const double vs = theta_[2];
      return theta_[1] <= Law::kParameterLowerBounds[1] || vs <= 1.0001 * Law::kParameterLowerBounds[2] ||
             vs < o_.sliding_margin * v_max_ || vs > v_max_;
    } else {
      return false;
    }
  }

  void shooting_passes(const std::string& label) {
    std::vector<double> w(log_.samples(), 1.0);
    // Three reweighted passes, the first weighed by the residuals of the starting point
    // (outliers stand out from the start, and plain least squares on them converges slowly).
    const int passes = o_.loss == RobustLoss::kNone ? 1 : 3;
    if (o_.loss != RobustLoss::kNone) {
      std::vector<long> index;
      const std::vector<double> r = position_residuals(index);
      irls_weights(o_.loss, loss_scale(o_, statistics(r).robust_sigma, 1e-12 * (statistics(r).rms + 1e-300)), r, index,
                   w);
    }
    for (int pass = 0; pass < passes; ++pass) {
      ceres::Problem problem;
      build_simulation_problem(problem, w);
      result_.stages.push_back(
          solve("simulation_error, pass " + std::to_string(pass + 1) + label, problem, o_, where("", stage_samples())));
      result_.estimate_stage = result_.stages.size() - 1;
      std::vector<long> index;
      const std::vector<double> r = position_residuals(index);
      result_.position_residuals = statistics(r);
      sim_scale_ =
          loss_scale(o_, result_.position_residuals.robust_sigma, 1e-12 * (result_.position_residuals.rms + 1e-300));
      if (pass + 1 < passes) irls_weights(o_.loss, sim_scale_, r, index, w);
    }
  }

  // ---- Covariance -------------------------------------------------------------------------

  void covariance() {
    // (JᵀJ)⁻¹ of the unweighted problem at the solution, times Huber's factor.
    report("covariance", stage_samples());
    ceres::Problem problem;
    const std::vector<double> ones(log_.samples(), 1.0);
    std::vector<double> r;
    std::vector<long> index;
    double factor;
    if (o_.simulation_error) {
      build_simulation_problem(problem, ones);
      r = position_residuals(index);
      long chains = 0;
      for (const Segment& s : segments_) chains += s.linked ? 0 : 1;
      factor = variance_factor(r, o_.loss, sim_scale_, free_parameters() + 2 * static_cast<int>(chains));
      result_.whiteness = whiteness(r, index);
    } else {
      configure_theta(problem);
      add_equation_blocks(problem, sign_, ones);
      r = equation_residuals(sign_);
      factor = variance_factor(r, o_.loss, ee_scale_, free_parameters());
    }
    Eigen::Matrix<double, L::kSize, L::kSize, Eigen::RowMajor> c = decltype(c)::Zero();
    if (o_.simulation_error) {
      // The segments' initial states are unknowns too: ceres::Covariance eliminates them.
      ceres::Covariance::Options co;
      co.num_threads = o_.threads;
      ceres::Covariance cov(co);
      const std::vector<std::pair<const double*, const double*>> blocks = {{theta_.data(), theta_.data()}};
      if (!cov.Compute(blocks, &problem)) throw not_identifiable(information(problem));
      cov.GetCovarianceBlock(theta_.data(), theta_.data(), c.data());
    } else {
      // θ is the only unknown: (JᵀJ)⁻¹ directly, through the columns scaled to unit norm.
      // (ceres::Covariance tests the rank of the unscaled Jacobian, and refuses parameters of
      // very different scales, such as a Stribeck velocity of 1e-3 beside forces of 1.)
      const Information info = information(problem);
      if (!(info.eigen.eigenvalues()[0] > kMinReciprocalCondition * info.eigen.eigenvalues().maxCoeff())) {
        throw not_identifiable(info);
      }
      const Eigen::MatrixXd& v = info.eigen.eigenvectors();
      const Eigen::MatrixXd inverse = v * info.eigen.eigenvalues().cwiseInverse().asDiagonal() * v.transpose();
      for (std::size_t a = 0; a < info.free.size(); ++a) {
        for (std::size_t b = 0; b < info.free.size(); ++b) {
          c(info.free[a], info.free[b]) = info.scale[a] * inverse(a, b) * info.scale[b];
        }
      }
    }
    c *= factor;
    const Eigen::MatrixXd robust = robust_covariance(problem);  // the free parameters, in θ's order

    std::vector<int> fitted;
    for (int i = 0; i < L::kSize; ++i) {
      const bool is_fitted = is_free(i);
      const std::string name = parameter_name(i);
      ParameterEstimate p{name, theta_[i], 0.0, is_fitted, std::nullopt};
      if (is_fitted) {
        const auto f = static_cast<Eigen::Index>(fitted.size());
        p.standard_error = std::sqrt(std::max(0.0, c(i, i)));
        p.robust_standard_error = std::sqrt(std::max(0.0, robust(f, f)));
        fitted.push_back(i);
        result_.correlation_names.push_back(name);
      }
      se_[i] = p.standard_error;
      result_.parameters.push_back(p);
    }
    if constexpr (Law::kParameterCount > 1 && std::string_view(Law::kParameterNames[1]) == "static_minus_coulomb") {
      // Fs = Fc + (Fs − Fc): var = c00 + c11 + 2 c01. (The Coulomb–viscous law has a static
      // level too, for the simulator's stiction, but does not fit it: its θ1 is the viscous σ2.)
      // The friction parameters are always fitted, so they are the first free ones.
      result_.parameters.push_back({"static_friction", theta_[0] + theta_[1],
                                    std::sqrt(std::max(0.0, c(0, 0) + c(1, 1) + 2.0 * c(0, 1))), false,
                                    std::sqrt(std::max(0.0, robust(0, 0) + robust(1, 1) + 2.0 * robust(0, 1)))});
    }
    const int nf = static_cast<int>(fitted.size());
    result_.correlation.resize(nf, nf);
    for (int a = 0; a < nf; ++a) {
      for (int b = 0; b < nf; ++b) {
        const double d = std::sqrt(c(fitted[a], fitted[a]) * c(fitted[b], fitted[b]));
        result_.correlation(a, b) = d > 0.0 ? c(fitted[a], fitted[b]) / d : (a == b ? 1.0 : 0.0);
      }
    }
  }

  /// The clustered sandwich covariance (clustered_sandwich) of the free parameters, in θ's order,
  /// of the unweighted problem at the solution. The clusters: the sliding segments, whose
  /// residuals share one simulation (and a law that misses the joint's friction leaves them
  /// correlated along it), or, for the equation error alone, blocks of segment_length samples.
  /// The continuity residuals are constraints, weighed as least squares in their segment's cluster.
  Eigen::MatrixXd robust_covariance(ceres::Problem& problem) {
    ceres::Problem::EvaluateOptions eo;
    if (o_.simulation_error) {
      for (std::array<double, 2>& x : states_) eo.parameter_blocks.push_back(x.data());
    }
    eo.parameter_blocks.push_back(theta_.data());
    eo.apply_loss_function = false;
    std::vector<double> r;
    ceres::CRSMatrix jacobian;
    problem.Evaluate(eo, nullptr, &r, nullptr, &jacobian);
    std::vector<SandwichRow> rows;
    rows.reserve(r.size());
    std::size_t i = 0;
    if (o_.simulation_error) {
      for (std::size_t s = 0; s < segments_.size(); ++s) {
        for (long k = 0; k < segments_[s].length; ++k, ++i) {
          const Score score = loss_score(o_.loss, sim_scale_, r[i]);
          rows.push_back({score.psi, score.slope, static_cast<int>(s)});
        }
        for (int k = 0; segments_[s].linked && k < 2; ++k, ++i) rows.push_back({r[i], 1.0, static_cast<int>(s)});
      }
      result_.robust_clusters = static_cast<long>(segments_.size());
    } else {
      for (; i < r.size(); ++i) {
        const Score score = loss_score(o_.loss, ee_scale_, r[i]);
        rows.push_back({score.psi, score.slope, static_cast<int>(i / o_.segment_length)});
      }
      result_.robust_clusters = static_cast<long>((r.size() + o_.segment_length - 1) / o_.segment_length);
    }
    require(result_.robust_clusters >= 2,
            "identification: joint " + std::to_string(joint_) + ": the robust covariance needs at least 2 " +
                (o_.simulation_error ? "sliding segments" : "blocks of segment_length samples") + ", the log has " +
                std::to_string(result_.robust_clusters) + "; lower segment_length");
    return clustered_sandwich(jacobian, rows, static_cast<int>(result_.robust_clusters), free_parameters());
  }

  static std::string parameter_name(int i) {
    const char* extra[] = {"inertia", "gravity", "offset"};
    return i < Law::kParameterCount ? Law::kParameterNames[i] : extra[i - Law::kParameterCount];
  }

  bool is_free(int i) const {
    const bool free_extra[] = {o_.fit_inertia, o_.fit_gravity, o_.fit_offset};
    return i < Law::kParameterCount || free_extra[i - Law::kParameterCount];
  }

  /// The information matrix JᵀJ of the free parameters (the segments' initial states held at the
  /// solution), each column scaled to unit norm: scaled = D JᵀJ D, with its eigen decomposition.
  struct Information {
    std::vector<int> free;  ///< θ's index of each row
    Eigen::VectorXd scale;  ///< D
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen;
  };

  Information information(ceres::Problem& problem) {
    ceres::Problem::EvaluateOptions eo;
    eo.parameter_blocks = {theta_.data()};
    eo.apply_loss_function = false;
    ceres::CRSMatrix jacobian;
    problem.Evaluate(eo, nullptr, nullptr, nullptr, &jacobian);
    Information info;
    for (int i = 0; i < L::kSize; ++i) {
      if (is_free(i)) info.free.push_back(i);
    }
    const int nf = static_cast<int>(info.free.size());
    require(jacobian.num_cols == nf, "identification: the Jacobian has " + std::to_string(jacobian.num_cols) +
                                         " columns for " + std::to_string(nf) + " free parameters");
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(nf, nf);
    for (int r = 0; r < jacobian.num_rows; ++r) {
      for (int a = jacobian.rows[r]; a < jacobian.rows[r + 1]; ++a) {
        for (int b = jacobian.rows[r]; b < jacobian.rows[r + 1]; ++b) {
          m(jacobian.cols[a], jacobian.cols[b]) += jacobian.values[a] * jacobian.values[b];
        }
      }
    }
    // A parameter without any effect has a zero column: scale 1 keeps it as a zero eigenvalue.
    info.scale = m.diagonal().cwiseSqrt();
    for (int i = 0; i < nf; ++i) info.scale[i] = info.scale[i] > 0.0 ? 1.0 / info.scale[i] : 1.0;
    info.eigen.compute(info.scale.asDiagonal() * m * info.scale.asDiagonal());
    return info;
  }

  /// The refusal, with what the information matrix says: its condition number, its weakest
  /// direction (the eigenvector of the smallest eigenvalue: the combination of parameters the log
  /// does not determine), and the friction parameters that sit at their lower bound, where a fit
  /// often loses one (a Stribeck velocity at its bound leaves Fs − Fc without effect).
  std::runtime_error not_identifiable(const Information& info) const {
    const Eigen::VectorXd& lambda = info.eigen.eigenvalues();  // ascending
    const Eigen::VectorXd weakest = info.eigen.eigenvectors().col(0);
    std::ostringstream out;
    out << "identification: joint " << joint_
        << ": the parameters are not identifiable from this log: its information matrix (columns scaled to unit "
           "norm) has the condition number "
        << (lambda[0] > 0.0 ? describe_value(lambda.maxCoeff() / lambda[0]) : std::string("infinity"))
        << ", and the log does not determine the direction";
    for (std::size_t i = 0; i < info.free.size(); ++i) {
      if (std::abs(weakest[i]) < 0.1) continue;  // the components that make the direction
      out << " " << (weakest[i] < 0.0 ? "-" : "+") << std::setprecision(2) << std::abs(weakest[i]) << " "
          << parameter_name(info.free[i]);
    }
    std::string at_bound;
    for (int i = 0; i < Law::kParameterCount; ++i) {
      const double lower = Law::kParameterLowerBounds[i];
      if (theta_[i] <= lower + 1e-6 * std::max(1.0, std::abs(lower))) {
        at_bound += std::string(at_bound.empty() ? "" : ", ") + parameter_name(i) + " = " + describe_value(theta_[i]);
      }
    }
    if (!at_bound.empty()) {
      out << "; the fit ended at the lower bound of " << at_bound
          << " (a start that leads there, or a term the log does not show): fit a law without that term, or "
             "start elsewhere";
    } else {
      out << "; excite the joint more along that direction, or fit fewer terms";
    }
    return std::runtime_error(out.str());
  }

  // ---- f+ and gains -----------------------------------------------------------------------

  /// The terms of f+ with every uncertain parameter moved k standard errors towards a larger
  /// bound: friction up, J down.
  FPlusBound f_plus_at(double k, double range, double a_max, double residual_margin) const {
    std::array<double, L::kSize> up = theta_;
    for (int i = 0; i < Law::kParameterCount; ++i) up[i] += k * se_[i];
    const Law friction = law_.with_parameters(up.data());
    const double j_low = theta_[L::kInertia] - k * se_[L::kInertia];
    require(j_low > 0.0, "identification: joint " + std::to_string(joint_) + ": the inertia " +
                             describe_value(theta_[L::kInertia]) + " is not determined within " + describe_value(k) +
                             " standard errors (" + describe_value(se_[L::kInertia]) + "); f+ would be unbounded");
    FPlusBound f;
    f.velocity_range = range;
    // Condition (5): ||f(t,x1,x2,u) − f(t,x1,x̂2,u) + ξ|| <= f+. ξ = −P_unknown(q̇)/J; the
    // observer's f holds σ2 q̇ / J when nominal_viscous, so f(x2) − f(x̂2) = −σ2 e2 / J with
    // |e2| <= range for an observer started at rest (as in the paper's example).
    f.unknown_friction = (o_.nominal_viscous ? friction.bound(0.0) : friction.bound(range)) / j_low;
    f.velocity_mismatch = o_.nominal_viscous ? friction.viscous * range / j_low : 0.0;
    // The observer's G, c and J are off by up to k σ: |ΔG| + |Δc| over J, and |ΔJ| |q̈| / J.
    f.nominal_uncertainty = k * (se_[L::kGravity] + se_[L::kOffset] + se_[L::kInertia] * a_max) / j_low;
    f.residual_margin = residual_margin;
    f.total = f.unknown_friction + f.residual_margin + f.velocity_mismatch + f.nominal_uncertainty;
    return f;
  }

  /// The observer's model error along the log, ξ̂_k = a_k − f̂(y_k, v_k, (u_{k−1} + u_k)/2), with
  /// the reference smoother's a_k and v_k and the observer's model f̂ = (u − σ2 v − G sin y − c) / J
  /// at the estimate (σ2 v only when nominal_viscous): the largest |ξ̂_k| with |v_k| <= range.
  /// Unlike the fitted law's bound it sees what the law cannot represent (a Stribeck dip fitted
  /// as Coulomb, a disturbance), as far as the smoother resolves it.
  double observed_unknown(double range) const {
    using std::sin;
    const long m = o_.reference_half_width, n = log_.samples();
    require(n > 2 * m + 1, "identification: the log has " + std::to_string(n) +
                               " samples, too few for the reference smoother's window of " + std::to_string(2 * m + 1) +
                               "; lower reference_half_width");
    const Law estimate = law_.with_parameters(theta_.data());
    const double viscous = o_.nominal_viscous ? estimate.viscous : 0.0;
    double worst = 0.0;
    for (long k = std::max(m, 1L); k < n - m; ++k) {
      const double v = reference_v_[k];
      if (std::abs(v) > range) continue;
      const double model =
          (0.5 * (u_[k - 1] + u_[k]) - viscous * v - theta_[L::kGravity] * sin(y_[k]) - theta_[L::kOffset]) /
          theta_[L::kInertia];
      worst = std::max(worst, std::abs(reference_a_[k] - model));
    }
    return worst;
  }

  /// The largest |q̈| along the log by the identified model, |u − P(v) − G sin y − c| / J with
  /// the input held on either side of t_k: the smoothed v enters only P, so the sensor noise
  /// barely moves it, unlike the smoother's own q̈ (noise amplified by 1/h²). At v = 0 the dry
  /// force is 0 (the exact sign), so a stuck joint counts |u| / J, more than its q̈ = 0.
  double model_acceleration_bound() const {
    using std::sin;
    const long m = o_.smoother_half_width, n = log_.samples();
    const Law friction = law_.with_parameters(theta_.data());
    double bound = 0.0;
    for (long k = std::max(m, 1L); k < n - m; ++k) {
      const double rest = friction.force(v_[k]) + theta_[L::kGravity] * sin(y_[k]) + theta_[L::kOffset];
      for (double u : {u_[k - 1], u_[k]}) bound = std::max(bound, std::abs(u - rest) / theta_[L::kInertia]);
    }
    return bound;
  }

  void f_plus_and_gains() {
    const long m = o_.smoother_half_width, n = log_.samples();
    report("f+ and gains", n);
    double a_max = 0.0;
    for (long k = m; k < n - m; ++k) a_max = std::max(a_max, std::abs(a_[k]));
    const double range = o_.velocity_range > 0.0 ? o_.velocity_range : v_max_;
    // The model error the fitted law does not cover: what the log shows beyond the law's bound
    // at the estimate, with 3 standard deviations of the reference's noise on top (the observed
    // maximum is one noisy sample; a peak the noise lowered is still covered with 99.9 %).
    const double observed = observed_unknown(range);
    const double noise = savitzky_golay_acceleration_noise(position_noise_, log_.step, o_.reference_half_width);
    const double law_bound = f_plus_at(0.0, range, a_max, 0.0).unknown_friction;
    const double margin = std::max(0.0, observed + kReferenceNoiseSigmas * noise - law_bound);
    result_.f_plus = f_plus_at(o_.k_sigma, range, a_max, margin);
    result_.f_plus.at_estimate = f_plus_at(0.0, range, a_max, margin).total;
    result_.f_plus.observed_unknown = observed;
    result_.f_plus.reference_noise = noise;
    result_.f_plus.acceleration_bound = model_acceleration_bound();
    const double fp = result_.f_plus.total;
    const SuperTwistingGains c5 = design_gains_condition5(fp, o_.q, o_.lambda_safety);
    result_.gains.push_back({"condition5", c5, check_condition5(c5.alpha, c5.lambda, fp, o_.q)});
    // Levant's rule with L = f+: the bound on the unknown part of q̈ plays the part of the
    // Lipschitz constant of the differentiated signal's derivative.
    const SuperTwistingGains lv = levant_gains(fp);
    result_.gains.push_back({"levant", lv, check_condition5(lv.alpha, lv.lambda, fp, o_.q)});

    const Law estimate = law_.with_parameters(theta_.data());
    result_.model = FrictionJoint<Law>{.inertia = theta_[L::kInertia],
                                       .gravity = theta_[L::kGravity],
                                       .offset = theta_[L::kOffset],
                                       .joint_friction = estimate}
                        .describe();
    result_.smoothed_velocity = v_;
  }

  const MotionLog& log_;
  int joint_;
  IdentificationOptions o_;
  Law law_;
  const std::vector<double>& y_;
  const std::vector<double>& u_;
  std::vector<double> v_, a_;
  std::vector<double> reference_v_, reference_a_;  ///< of the reference smoother (f+'s observed term)
  double position_noise_ = 0.0;                    ///< the standard deviation of y's noise
  double v_max_ = 0.0;
  SignFunction sign_{};
  double ee_scale_ = 0.0, sim_scale_ = 0.0;
  std::array<double, L::kSize> theta_{};
  std::array<double, L::kSize> se_{};
  std::vector<Segment> segments_;
  std::vector<std::array<double, 2>> states_;
  JointIdentification result_;
};

nlohmann::json starts_json(const JointIdentification& j) {
  nlohmann::json starts = nlohmann::json::array();
  for (const FitStart& s : j.starts) {
    nlohmann::json parameters = nlohmann::json::object();
    for (std::size_t i = 0; i < s.parameters.size(); ++i) parameters[j.parameters[i].name] = s.parameters[i];
    starts.push_back({{"start", s.start},
                      {"residual_sum_of_squares", s.residual_sum_of_squares},
                      {"parameters", parameters},
                      {"kept", s.kept}});
  }
  return starts;
}

nlohmann::json adequacy_json(const JointIdentification& j) {
  nlohmann::json laws = nlohmann::json::array();
  for (const LawFit& f : j.laws) {
    if (!f.error.empty()) {
      laws.push_back({{"model", f.model}, {"error", f.error}});
      continue;
    }
    laws.push_back({{"model", f.model},
                    {"samples", f.samples},
                    {"residual_sum_of_squares", f.residual_sum_of_squares},
                    {"parameters", f.parameters},
                    {"bic", f.bic}});
  }
  nlohmann::json doc = {{"laws", laws}};
  if (j.whiteness.tested) {
    doc["whiteness"] = {{"test", "ljung_box"},
                        {"lags", j.whiteness.lags},
                        {"lag1_autocorrelation", j.whiteness.lag1_autocorrelation},
                        {"statistic", j.whiteness.statistic},
                        {"p_value", j.whiteness.p_value},
                        {"white", !(j.whiteness.p_value < kWhitenessPValue)}};
  }
  return doc;
}

nlohmann::json to_json(const ResidualStatistics& s) {
  return {{"count", s.count},
          {"rms", s.rms},
          {"max_abs", s.max_abs},
          {"robust_sigma", s.robust_sigma},
          {"beyond_3_robust_sigma", s.beyond_3_sigma}};
}

}  // namespace

const char* to_string(FrictionModel model) {
  return model == FrictionModel::kCoulombViscous ? "coulomb_viscous" : "stribeck";
}

const char* to_string(RobustLoss loss) {
  return loss == RobustLoss::kNone ? "none" : loss == RobustLoss::kHuber ? "huber" : "cauchy";
}

void IdentificationOptions::validate() const {
  require_positive(stribeck_shape, "identify.stribeck_shape");
  require_positive(inertia, "identify.inertia");
  require(smoother_half_width >= 2,
          "identify.smoother_half_width must be >= 2, got " + std::to_string(smoother_half_width));
  require(reference_half_width >= 2,
          "identify.reference_half_width must be >= 2, got " + std::to_string(reference_half_width));
  require(annealing_steps >= 1, "identify.annealing_steps must be >= 1, got " + std::to_string(annealing_steps));
  require(segment_length >= 2, "identify.segment_length must be >= 2, got " + std::to_string(segment_length));
  require(substeps >= 1, "identify.substeps must be >= 1, got " + std::to_string(substeps));
  require(std::isfinite(sliding_margin) && sliding_margin >= 0.0 && sliding_margin < 1.0,
          "identify.sliding_margin must lie in [0, 1), got " + describe_value(sliding_margin));
  require_non_negative(loss_scale, "identify.loss_scale");
  require(max_iterations >= 1, "identify.max_iterations must be >= 1, got " + std::to_string(max_iterations));
  require(threads >= 1, "identify.threads must be >= 1, got " + std::to_string(threads));
  require_non_negative(k_sigma, "identify.k_sigma");
  require_non_negative(velocity_range, "identify.velocity_range");
  require(std::isfinite(q) && q > 0.0 && q < 1.0,
          "identify.q must lie strictly between 0 and 1, got " + describe_value(q));
  require(std::isfinite(lambda_safety) && lambda_safety > 1.0,
          "identify.lambda_safety must be > 1, got " + describe_value(lambda_safety));
}

nlohmann::json IdentificationOptions::describe() const {
  return {{"model", to_string(model)},
          {"stribeck_shape", stribeck_shape},
          {"fit_inertia", fit_inertia},
          {"inertia", inertia},
          {"fit_gravity", fit_gravity},
          {"fit_offset", fit_offset},
          {"smoother", {{"kind", "savitzky_golay_quadratic"}, {"half_width", smoother_half_width}}},
          {"reference_smoother", {{"kind", "savitzky_golay_quadratic"}, {"half_width", reference_half_width}}},
          {"sign_annealing",
           {{"kind", "tanh"}, {"steps", annealing_steps}, {"widths", "max|v| * 10^(-1.5 - s/2), s = 0..steps-1"}}},
          {"simulation_error", simulation_error},
          {"max_iterations", max_iterations},
          {"segment_length", segment_length},
          {"link_segments", link_segments},
          {"substeps", substeps},
          {"sliding_margin", sliding_margin},
          {"loss", to_string(loss)},
          {"loss_scale", loss_scale},
          {"k_sigma", k_sigma},
          {"velocity_range", velocity_range},
          {"nominal_viscous", nominal_viscous},
          {"q", q},
          {"lambda_safety", lambda_safety}};
}

const ParameterEstimate& find_parameter(const std::vector<ParameterEstimate>& parameters, const std::string& name,
                                        const std::string& what) {
  for (const ParameterEstimate& p : parameters) {
    if (p.name == name) return p;
  }
  throw std::invalid_argument(what + ": no parameter named '" + name + "'");
}

const ParameterEstimate& JointIdentification::parameter(const std::string& name) const {
  return find_parameter(parameters, name, "identification");
}

namespace {

/// The fit of JointIdentification's estimate as a LawFit.
LawFit law_fit(FrictionModel model, const IdentificationOptions& o, const JointIdentification& joint) {
  const ResidualStatistics& r = o.simulation_error ? joint.position_residuals : joint.equation_residuals;
  LawFit fit;
  fit.model = to_string(model);
  fit.samples = r.count;
  fit.residual_sum_of_squares = sum_of_squares(r);
  for (const ParameterEstimate& p : joint.parameters) fit.parameters += p.fitted ? 1 : 0;
  const double n = static_cast<double>(std::max(1L, r.count));
  fit.bic = n * std::log(std::max(fit.residual_sum_of_squares, 1e-300) / n) + fit.parameters * std::log(n);
  return fit;
}

void add_whiteness_warnings(Identification& id) {
  for (const JointIdentification& j : id.joints) {
    const ResidualWhiteness& w = j.whiteness;
    if (!w.tested || !(w.p_value < kWhitenessPValue)) continue;
    std::ostringstream out;
    out << std::setprecision(4) << "joint " << j.joint
        << ": the position residuals are not white (Ljung-Box Q = " << w.statistic << " over " << w.lags
        << " lags, p = " << w.p_value << " < " << kWhitenessPValue << "; lag-1 autocorrelation "
        << w.lag1_autocorrelation
        << "): the law misses part of the joint's dynamics, so the classical standard errors are too small (use the "
           "robust ones) and the parameters are the law's best fit to this motion, not the joint's";
    id.warnings.push_back(out.str());
  }
}

}  // namespace

void warn_of_distinct_minima(Identification& id) {
  for (const JointIdentification& j : id.joints) {
    if (j.starts.size() < 2) continue;
    double lowest = j.starts[0].residual_sum_of_squares, highest = lowest;
    for (const FitStart& s : j.starts) {
      lowest = std::min(lowest, s.residual_sum_of_squares);
      highest = std::max(highest, s.residual_sum_of_squares);
    }
    if (!(highest - lowest > kDistinctMinima * lowest)) continue;
    std::ostringstream out;
    out << std::setprecision(4) << "joint " << j.joint << ": local minima: the shooting fit's starts ended apart (";
    for (std::size_t k = 0; k < j.starts.size(); ++k) {
      const FitStart& s = j.starts[k];
      out << (k ? "; " : "") << "from " << s.start << ": residual sum of squares " << s.residual_sum_of_squares
          << " rad^2 at";
      for (std::size_t i = 0; i < s.parameters.size(); ++i) {
        const ParameterEstimate& p = j.parameters[i];
        if (p.fitted) out << " " << p.name << " " << s.parameters[i];
      }
      out << (s.kept ? ", kept" : "");
    }
    out << "): the kept estimate (the smaller robust residual) is the best found, not necessarily the best there is; "
           "another --inertia start, or "
           "--stribeck-shape, may find a lower one";
    id.warnings.push_back(out.str());
  }
}

void compare_laws(const MotionLog& log, Identification& id) {
  const FrictionModel chosen = id.options.model;
  for (JointIdentification& j : id.joints) j.laws = {law_fit(chosen, id.options, j)};
  for (FrictionModel other : {FrictionModel::kCoulombViscous, FrictionModel::kStribeck}) {
    if (other == chosen) continue;
    IdentificationOptions o = id.options;
    o.model = other;
    try {
      const Identification fit = identify(log, o);
      for (std::size_t j = 0; j < id.joints.size(); ++j) id.joints[j].laws.push_back(law_fit(other, o, fit.joints[j]));
    } catch (const std::exception& e) {
      for (JointIdentification& j : id.joints) j.laws.push_back({.model = to_string(other), .error = e.what()});
    }
  }
  for (const JointIdentification& j : id.joints) {
    const LawFit& mine = j.laws.front();
    for (std::size_t k = 1; k < j.laws.size(); ++k) {
      const LawFit& other = j.laws[k];
      if (!other.error.empty() || other.samples != mine.samples || !(mine.bic - other.bic > kClearlyWorseBic)) continue;
      std::ostringstream out;
      out << std::setprecision(4) << "joint " << j.joint << ": the " << other.model
          << " law fits the log clearly better than the chosen " << mine.model << " (BIC " << other.bic << " against "
          << mine.bic << ", lower by " << mine.bic - other.bic << " > " << kClearlyWorseBic
          << "; residual sum of squares " << other.residual_sum_of_squares << " against "
          << mine.residual_sum_of_squares << " over " << mine.samples << " samples): consider --model " << other.model;
      id.warnings.push_back(out.str());
    }
  }
}

Identification identify(const MotionLog& log, const IdentificationOptions& options) {
  options.validate();
  require(log.joints() >= 1 && log.samples() >= 3, "identification: the log is empty");
  const auto start = std::chrono::steady_clock::now();
  Identification result;
  result.options = options;
  for (int j = 0; j < log.joints(); ++j) {
    if (options.model == FrictionModel::kCoulombViscous) {
      result.joints.push_back(JointFit<CoulombViscousFriction>(log, j, options).run());
    } else {
      result.joints.push_back(JointFit<StribeckFriction>(log, j, options).run());
    }
  }
  add_whiteness_warnings(result);
  warn_of_distinct_minima(result);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

nlohmann::json to_json(const Identification& id) {
  nlohmann::json joints = nlohmann::json::array();
  for (const JointIdentification& j : id.joints) {
    nlohmann::json params = nlohmann::json::object();
    for (const ParameterEstimate& p : j.parameters) {
      params[p.name] = {{"value", p.value}, {"standard_error", p.standard_error}, {"fitted", p.fitted}};
      if (p.robust_standard_error) params[p.name]["robust_standard_error"] = *p.robust_standard_error;
    }
    nlohmann::json corr = nlohmann::json::array();
    for (int a = 0; a < j.correlation.rows(); ++a) {
      std::vector<double> row(j.correlation.cols());
      for (int b = 0; b < j.correlation.cols(); ++b) row[b] = j.correlation(a, b);
      corr.push_back(row);
    }
    nlohmann::json stages = nlohmann::json::array();
    for (const FitStage& s : j.stages) {
      stages.push_back({{"name", s.name},
                        {"report", s.report},
                        {"termination", s.termination},
                        {"iterations", s.iterations},
                        {"initial_cost", s.initial_cost},
                        {"final_cost", s.final_cost},
                        {"seconds", s.seconds},
                        {"usable", s.usable},
                        {"converged", s.converged}});
    }
    nlohmann::json gains = nlohmann::json::array();
    for (const GainRecommendation& g : j.gains) {
      gains.push_back(
          {{"rule", g.rule}, {"alpha", g.gains.alpha}, {"lambda", g.gains.lambda}, {"condition5", to_json(g.check)}});
    }
    joints.push_back(
        {{"joint", j.joint},
         {"model", j.model},
         {"parameters", params},
         {"correlation", {{"names", j.correlation_names}, {"matrix", corr}}},
         {"residuals",
          {{"equation_error_N_m", to_json(j.equation_residuals)}, {"position_rad", to_json(j.position_residuals)}}},
         {"segments", {{"total", j.segments}, {"sliding_used", j.sliding_segments}}},
         {"robust_covariance", {{"kind", "sandwich, clustered"}, {"clusters", j.robust_clusters}}},
         {"adequacy", adequacy_json(j)},
         {"starts", starts_json(j)},
         {"f_plus",
          {{"value", j.f_plus.total},
           {"k_sigma", id.options.k_sigma},
           {"velocity_range", j.f_plus.velocity_range},
           {"unknown_friction", j.f_plus.unknown_friction},
           {"observed_unknown", j.f_plus.observed_unknown},
           {"reference_noise", j.f_plus.reference_noise},
           {"residual_margin", j.f_plus.residual_margin},
           {"velocity_mismatch", j.f_plus.velocity_mismatch},
           {"nominal_uncertainty", j.f_plus.nominal_uncertainty},
           {"at_estimate", j.f_plus.at_estimate},
           {"acceleration_bound", j.f_plus.acceleration_bound}}},
         {"gains", gains},
         {"solver_stages", stages},
         {"estimate_stage", j.stages.at(j.estimate_stage).name},
         {"estimate_converged", j.estimate_converged()}});
  }
  return {{"options", id.options.describe()}, {"seconds", id.seconds}, {"warnings", id.warnings}, {"joints", joints}};
}

long fit_csv_stride(long samples, long max_rows) {
  require(max_rows >= 1, "identify.fit_csv_rows must be >= 1, got " + std::to_string(max_rows));
  return std::max(1L, (samples + max_rows - 1) / max_rows);
}

std::string fit_csv(const MotionLog& log, const JointIdentification& joint, long stride) {
  require(stride >= 1, "identify.fit_csv_stride must be >= 1, got " + std::to_string(stride));
  std::ostringstream out;
  out.precision(12);
  out << "t,y,q_simulated,residual,v_smoothed\n";
  // An empty cell where there is no value (outside the sliding segments): never a NaN in a file.
  const auto cell = [](double x) {
    if (!std::isfinite(x)) return std::string();
    std::ostringstream s;
    s << std::setprecision(12) << x;
    return s.str();
  };
  for (long k = 0; k < log.samples(); k += stride) {
    const double sim = joint.simulated_position.empty() ? kNaN : joint.simulated_position[k];
    const double y = log.q[joint.joint][k];
    out << log.t[k] << "," << y << "," << cell(sim) << "," << cell(sim - y) << ","
        << cell(joint.smoothed_velocity.empty() ? kNaN : joint.smoothed_velocity[k]) << "\n";
  }
  return out.str();
}

}  // namespace stobench
