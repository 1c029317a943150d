#pragma once
// Extended Kalman filter on the nominal model (Simon, "Optimal State Estimation", Wiley 2006,
// §13.2, the hybrid-free discrete EKF), state x = (q, q̇) or, with the friction level augmented,
// x = (q, q̇, c) with c a random walk (Simon §13.5 parameter estimation by state augmentation):
//   q' = q̇,  q̇' = f(t, q, q̇, u) − c ∘ s_w(q̇),  c' = w_c
// where s_w(v) = tanh(v / w) is the smoothed sign of estimators/sign.h: c is the level of a Coulomb
// term the model lacks, in acceleration units like f+ (Ps/J for the paper's pendulum).
//
// Process model: one classical RK4 step of length δ with u held (zero-order hold),
//   x_{k+1} = φ(x_k, u_k),   F_k = ∂φ/∂x (x_k, u_k)
// with F_k from forward-mode automatic differentiation (dual numbers, dual_number.h) through the
// same RK4 and the same scalar-templated model and friction law. The Coulomb term of a model that
// contains it must use a smoothed sign (NominalTerms::dry_friction_sign), or its derivative would
// vanish almost everywhere. Covariance: for a decoupled model (DecoupledModel, estimator.h: f_j
// depends on coordinate j only) with diagonal P_0, Q and R, F_k and so P_k stay block diagonal, one
// 2 × 2 (3 × 3 with c) block per coordinate, and the filter keeps n blocks: n independent filters,
// O(n) per step; any other model keeps the full 2n × 2n (3n × 3n) covariance, O(n³). Process noise:
// white acceleration of density q_v on each q̇ (Bar-Shalom, Li and Kirubarajan, "Estimation with
// Applications to Tracking and Navigation", §6.2.2: Q_j = q_v [[δ³/3, δ²/2], [δ²/2, δ]]) and q_c δ
// on each c. Measurement y = q + v, v ~ N(0, R), R = diag(r). Joseph form (Bucy and Joseph 1968; Simon (5.19)),
//   P⁺ = (I − K H) P⁻ (I − K H)ᵀ + K R Kᵀ,
// which stays symmetric positive semi-definite for any gain, then symmetrized against rounding.
// Prediction: P⁻_{k+1} = F_k P⁺_k F_kᵀ + Q.

#include <Eigen/LU>
#include <array>
#include <cmath>
#include <string_view>
#include <utility>

#include "stobench/estimators/dual_number.h"
#include "stobench/estimators/estimator.h"
#include "stobench/estimators/parameter_checks.h"
#include "stobench/estimators/sign.h"

namespace stobench {

/// The EKF's noise model and initial covariance, per coordinate (the same with and without the
/// friction augmentation).
template <int N>
struct EkfParams {
  using V = Vec<N>;
  V measurement_variance;       ///< r [position²]
  V acceleration_density;       ///< q_v [(position/s²)² s]
  V initial_position_variance;  ///< P0 of q [position²]
  V initial_velocity_variance;  ///< P0 of q̇ [(position/s)²]
  // Used only with kAugmentFriction:
  V friction_walk_density = V::Zero();      ///< q_c [(position/s²)² / s]
  V initial_friction_variance = V::Zero();  ///< P0 of c [(position/s²)²]
  double friction_sign_width = 0.0;         ///< w of s_w [position/s]
};

template <NominalModel Model, bool kAugmentFriction = false>
class ExtendedKalmanFilter : public StepsBySample<ExtendedKalmanFilter<Model, kAugmentFriction>, Model::kDim> {
 public:
  static constexpr int kDim = Model::kDim;
  /// The states of one coordinate j: (q_j, q̇_j), and c_j with the friction augmentation.
  static constexpr int kJointStates = kAugmentFriction ? 3 : 2;
  static constexpr int kStateDim = kJointStates * kDim;
  /// The covariance is kept as kBlocks diagonal blocks: one per coordinate for a decoupled model,
  /// one (the full matrix) otherwise. Block b holds the state entries b, b + kBlocks, ...
  static constexpr int kBlocks = DecoupledModel<Model> ? kDim : 1;
  static constexpr int kBlockDim = kStateDim / kBlocks;
  static constexpr int kBlockMeasurements = kDim / kBlocks;  ///< the positions among a block's entries
  using V = Vec<kDim>;
  using State = Vec<kStateDim>;
  using Covariance = Mat<kStateDim>;
  using Block = Mat<kBlockDim>;
  using Blocks = std::array<Block, kBlocks>;

  using Params = EkfParams<kDim>;

  ExtendedKalmanFilter(Model model, Params params, double delta)
      : model_(std::move(model)), params_(std::move(params)), delta_(delta), rk4_weight_(delta / 6.0) {
    require_positive(params_.measurement_variance, "ekf.measurement_variance");
    require_positive(params_.acceleration_density, "ekf.acceleration_density");
    require_positive(params_.initial_position_variance, "ekf.initial_position_variance");
    require_positive(params_.initial_velocity_variance, "ekf.initial_velocity_variance");
    require_positive(delta_, "ekf.delta");
    if constexpr (kAugmentFriction) {
      require_positive(params_.friction_walk_density, "ekf.friction_walk_density");
      require_positive(params_.initial_friction_variance, "ekf.initial_friction_variance");
      require_positive(params_.friction_sign_width, "ekf.friction_sign_width");
    }
    if constexpr (requires { model_.terms(); }) {
      require(!model_.terms().dry_friction || model_.terms().dry_friction_sign.kind != SignFunction::Kind::kExact,
              "ekf: the model's Coulomb term needs a smoothed sign (terms.dry_friction_sign tanh or rational, "
              "width > 0) for its Jacobian, got an exact sign");
    }
    for (Block& b : p_) b.setIdentity();
    for (Block& b : q_) b.setZero();
    for (int j = 0; j < kDim; ++j) {
      const double qv = params_.acceleration_density[j];
      entry(q_, j, j) = qv * delta_ * delta_ * delta_ / 3.0;
      entry(q_, j, kDim + j) = entry(q_, kDim + j, j) = qv * delta_ * delta_ / 2.0;
      entry(q_, kDim + j, kDim + j) = qv * delta_;
      if constexpr (kAugmentFriction) entry(q_, 2 * kDim + j, 2 * kDim + j) = params_.friction_walk_density[j] * delta_;
    }
  }

  void reset(const Estimate<kDim>& x0) {
    x_.setZero();
    x_.template head<kDim>() = x0.q;
    x_.template segment<kDim>(kDim) = x0.qdot;
    for (Block& b : p_) b.setZero();
    for (int j = 0; j < kDim; ++j) {
      entry(p_, j, j) = params_.initial_position_variance[j];
      entry(p_, kDim + j, kDim + j) = params_.initial_velocity_variance[j];
      if constexpr (kAugmentFriction) entry(p_, 2 * kDim + j, 2 * kDim + j) = params_.initial_friction_variance[j];
    }
    screen_.clear();
    publish();
  }

  /// Sets the covariance (for tests of badly conditioned starts); symmetric positive definite.
  /// With one block per coordinate (a decoupled model) only the blocks' entries are used.
  void set_covariance(const Covariance& p) {
    for (int i = 0; i < kStateDim; ++i) {
      for (int k = 0; k < kStateDim; ++k) {
        if (i % kBlocks == k % kBlocks) entry(p_, i, k) = p(i, k);
      }
    }
  }

  /// A rejected sample (measurement_screen.h) skips the measurement update: x⁺ = x⁻, P⁺ = P⁻, so
  /// the covariance grows over a gap as the model's uncertainty does.
  const Estimate<kDim>& update(double t, const V& y) noexcept {
    t_ = t;
    if (!screen_.accepts(y)) {
      publish();
      return estimate_;
    }
    for (int b = 0; b < kBlocks; ++b) update_block(b, y);
    publish();
    return estimate_;
  }

  /// update then propagate (StepsBySample), flattened as propagate is: one function per step.
  [[gnu::flatten]] const Estimate<kDim>& step(const Sample<kDim>& s) noexcept {
    return StepsBySample<ExtendedKalmanFilter, kDim>::step(s);
  }

  /// Flattened (everything it calls inlined, the model's acceleration included): RK4 evaluates
  /// the model four times on dual numbers, and out of line each evaluation recomputes the
  /// model's constants (1/J, the smoothed sign's 1/w) and spills around the sine.
  [[gnu::flatten]] void propagate(const V& u) noexcept {
    // x⁻ = φ(x⁺, u), F = ∂φ/∂x by forward-mode autodiff. A block's entries are seeded with the
    // block's directions; the blocks of a decoupled model share them (its coordinate j's
    // derivatives depend on coordinate j's entries only), so the dual numbers are as wide as one
    // block, not as the state.
    using J = Dual<kBlockDim>;
    Vec<kStateDim, J> xj;
    for (int b = 0; b < kBlocks; ++b) {
      for (int l = 0; l < kBlockDim; ++l) xj[state_index(b, l)] = J(x_[state_index(b, l)], l);
    }
    const Vec<kStateDim, J> next = transition<J>(t_, xj, u);
    for (int i = 0; i < kStateDim; ++i) x_[i] = next[i].a;
    for (int b = 0; b < kBlocks; ++b) {
      Block f;
      for (int l = 0; l < kBlockDim; ++l) f.row(l) = next[state_index(b, l)].v.transpose();
      // P⁻ = F P⁺ Fᵀ + Q
      Block& p = p_[b];
      p = f * p * f.transpose() + q_[b];
      symmetrize(p);
    }
  }

  /// φ(x, u): one RK4 step of length δ from time t with u held, on any scalar T: with the
  /// stages x₁ = x, x_{i+1} = x + α_i k_i (α = δ/2, δ/2, δ) and k_i = (q̇_i, f_i, 0) at x_i,
  ///   φ(x, u) = x + (δ/6) (k1 + 2 k2 + 2 k3 + k4).
  template <typename T>
  Vec<kStateDim, T> transition(double t, const Vec<kStateDim, T>& x, const V& u) const {
    // Computed on the positions and velocities as vectors (the model's arguments, so no stage is
    // copied into them), with the position part of k_i being the stage's velocity q̇_i, and the
    // friction levels left as they are (c' = 0). The RK4 weights multiply as plain doubles: a
    // dual times a constant dual would compute the same products plus zero tangent terms
    // (c v + 0 a), twice the work for the same result. The held input is converted to T once.
    const double h = delta_;
    const Vec<kDim, T> held = u.template cast<T>();
    const Vec<kDim, T> q1 = x.template head<kDim>(), v1 = x.template segment<kDim>(kDim);
    const Vec<kDim, T> a1 = acceleration<T>(t, q1, v1, x, held);
    const Vec<kDim, T> q2 = q1 + (0.5 * h) * v1, v2 = v1 + (0.5 * h) * a1;
    const Vec<kDim, T> a2 = acceleration<T>(t + 0.5 * h, q2, v2, x, held);
    const Vec<kDim, T> q3 = q1 + (0.5 * h) * v2, v3 = v1 + (0.5 * h) * a2;
    const Vec<kDim, T> a3 = acceleration<T>(t + 0.5 * h, q3, v3, x, held);
    const Vec<kDim, T> q4 = q1 + h * v3, v4 = v1 + h * a3;
    const Vec<kDim, T> a4 = acceleration<T>(t + h, q4, v4, x, held);
    Vec<kStateDim, T> next;
    next.template head<kDim>() = q1 + rk4_weight_ * (v1 + 2.0 * v2 + 2.0 * v3 + v4);
    next.template segment<kDim>(kDim) = v1 + rk4_weight_ * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    if constexpr (kAugmentFriction) next.template tail<kDim>() = x.template tail<kDim>();
    return next;
  }

  /// x̂(t_k) from the last update (propagate does not change it).
  const Estimate<kDim>& estimate() const { return estimate_; }
  long rejected_measurements() const { return screen_.rejected(); }
  /// The filter's state and covariance: after update the posterior at t_k, after propagate the
  /// prior at t_{k+1}. The covariance of a decoupled model is its blocks, zero elsewhere.
  const State& state() const { return x_; }
  Covariance covariance() const { return assembled(p_); }
  Covariance process_noise() const { return assembled(q_); }
  /// The friction levels c (zero without augmentation).
  V friction_level() const {
    if constexpr (kAugmentFriction) return x_.template tail<kDim>();
    return V::Zero();
  }
  std::string_view name() const { return kAugmentFriction ? "ekf_friction" : "ekf"; }
  const Params& parameters() const { return params_; }
  double delta() const { return delta_; }
  const Model& model() const { return model_; }

 private:
  /// The state index of entry l of block b.
  static constexpr int state_index(int b, int l) { return b + l * kBlocks; }
  /// Entry (i, k) of the full matrix, in its block (i and k of the same block).
  static double& entry(Blocks& blocks, int i, int k) { return blocks[i % kBlocks](i / kBlocks, k / kBlocks); }
  static Covariance assembled(const Blocks& blocks) {
    Covariance m = Covariance::Zero();
    for (int b = 0; b < kBlocks; ++b) {
      for (int l = 0; l < kBlockDim; ++l) {
        for (int k = 0; k < kBlockDim; ++k) m(state_index(b, l), state_index(b, k)) = blocks[b](l, k);
      }
    }
    return m;
  }

  /// P ← (P + Pᵀ) / 2 against rounding, off the diagonal: on it (p + p) / 2 is p exactly (for p
  /// below half the largest double), and (a + b) / 2 is the same number at (i, k) and (k, i).
  static void symmetrize(Block& p) {
    for (int i = 0; i < kBlockDim; ++i) {
      for (int k = i + 1; k < kBlockDim; ++k) p(i, k) = p(k, i) = 0.5 * (p(i, k) + p(k, i));
    }
  }

  /// The measurement update of block b, whose positions are the coordinates b, ...,
  /// b + kBlockMeasurements − 1 of y.
  void update_block(int b, const V& y) {
    Block& p = p_[b];
    // K = P⁻ Hᵀ (H P⁻ Hᵀ + R)⁻¹ with H = [I 0]: the first kBlockMeasurements columns of P⁻.
    const Eigen::Matrix<double, kBlockDim, kBlockMeasurements> pht = p.template leftCols<kBlockMeasurements>();
    const Vec<kBlockMeasurements> r = params_.measurement_variance.template segment<kBlockMeasurements>(b);
    Mat<kBlockMeasurements> s = p.template topLeftCorner<kBlockMeasurements, kBlockMeasurements>();
    s.diagonal() += r;
    const Eigen::Matrix<double, kBlockDim, kBlockMeasurements> k = pht * s.inverse();
    Vec<kBlockMeasurements> innovation;
    for (int i = 0; i < kBlockMeasurements; ++i) innovation[i] = y[b + i] - x_[state_index(b, i)];
    const Vec<kBlockDim> correction = k * innovation;
    for (int l = 0; l < kBlockDim; ++l) x_[state_index(b, l)] += correction[l];
    // Joseph form: P⁺ = (I − K H) P⁻ (I − K H)ᵀ + K R Kᵀ, with K R Kᵀ evaluated first: a sum of
    // two triple products is assigned by an out-of-line Eigen routine, a triple product plus a
    // matrix (as in propagate) inline.
    Block i_kh = Block::Identity();
    i_kh.template leftCols<kBlockMeasurements>() -= k;
    const Block krk = k * r.asDiagonal() * k.transpose();
    p = i_kh * p * i_kh.transpose() + krk;
    symmetrize(p);
  }

  /// q̈ at a stage (q, q̇) of state x: the model's f, less c ∘ s_w(q̇) with the friction levels c of x.
  template <typename T>
  Vec<kDim, T> acceleration(double t, const Vec<kDim, T>& q, const Vec<kDim, T>& qdot, const Vec<kStateDim, T>& x,
                            const Vec<kDim, T>& u) const {
    Vec<kDim, T> a = model_.acceleration(t, q, qdot, u);
    if constexpr (kAugmentFriction) {
      const SignFunction smooth = SignFunction::tanh(params_.friction_sign_width);
      for (int j = 0; j < kDim; ++j) a[j] -= x[2 * kDim + j] * smooth(qdot[j]);
    }
    return a;
  }

  void publish() {
    estimate_.q = x_.template head<kDim>();
    estimate_.qdot = x_.template segment<kDim>(kDim);
  }

  Model model_;
  Params params_;
  double delta_;
  double rk4_weight_;  ///< δ / 6
  Blocks q_;
  State x_ = State::Zero();
  Blocks p_;
  Estimate<kDim> estimate_{};
  double t_ = 0.0;
  MeasurementScreen screen_;
};

}  // namespace stobench
