#include "identification/inverse_dynamics_fit.h"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "identification/zero_phase_filter.h"
#include "stobench/estimators/parameter_checks.h"

namespace stobench {
namespace {

/// The regressor X (one column per parameter, named) and the force y of joint j.
struct Regression {
  std::vector<std::string> names;
  Eigen::MatrixXd x;
  Eigen::VectorXd y;
};

Regression regression(const MotionLog& log, int joint, const InverseDynamicsOptions& o) {
  o.validate();
  require(joint >= 0 && joint < log.joints(),
          "idim: joint " + std::to_string(joint) + " is not in the log (" + std::to_string(log.joints()) + " joints)");
  const std::vector<double> q = filtfilt(butterworth_lowpass(o.filter_order, o.cutoff, 1.0 / log.step), log.q[joint]);
  const long n = log.samples();
  require(n > 2L * o.edge_samples + 2, "idim: the log has " + std::to_string(n) + " samples, too few for " +
                                           std::to_string(o.edge_samples) + " edge samples at each end");
  std::vector<double> acceleration, velocity, sign, gravity, force;
  const double h = log.step;
  for (long k = std::max(1, o.edge_samples); k < n - std::max(1, o.edge_samples); ++k) {
    const double v = (q[k + 1] - q[k - 1]) / (2.0 * h);  // central differences
    acceleration.push_back((q[k + 1] - 2.0 * q[k] + q[k - 1]) / (h * h));
    velocity.push_back(v);
    sign.push_back(v > 0.0 ? 1.0 : v < 0.0 ? -1.0 : 0.0);
    gravity.push_back(std::sin(q[k]));
    force.push_back(log.u[joint][k]);
  }
  Regression r;
  std::vector<std::vector<double>> columns;
  const auto add = [&](const std::string& name, std::vector<double> column) {
    r.names.push_back(name);
    columns.push_back(std::move(column));
  };
  add("inertia", std::move(acceleration));
  add("viscous", std::move(velocity));
  add("coulomb", std::move(sign));
  if (o.fit_gravity) add("gravity", std::move(gravity));
  if (o.fit_offset) add("offset", std::vector<double>(force.size(), 1.0));
  if (o.decimation > 1) {
    for (std::vector<double>& c : columns) c = decimate(c, o.decimation);
    force = decimate(force, o.decimation);
  }
  const long rows = static_cast<long>(force.size());
  r.x.resize(rows, static_cast<long>(columns.size()));
  for (std::size_t c = 0; c < columns.size(); ++c)
    r.x.col(static_cast<long>(c)) = Eigen::Map<Eigen::VectorXd>(columns[c].data(), rows);
  r.y = Eigen::Map<Eigen::VectorXd>(force.data(), rows);
  return r;
}

}  // namespace

void InverseDynamicsOptions::validate() const {
  require(edge_samples >= 0, "idim.edge_samples must be >= 0, got " + std::to_string(edge_samples));
  require(decimation >= 1, "idim.decimation must be >= 1, got " + std::to_string(decimation));
}

nlohmann::json InverseDynamicsOptions::describe() const {
  return {{"method", "idim_ls"},
          {"filter", {{"kind", "butterworth_lowpass_filtfilt"}, {"order", filter_order}, {"cutoff_hz", cutoff}}},
          {"derivatives", "central differences of the filtered position"},
          {"edge_samples", edge_samples},
          {"decimation",
           {{"factor", decimation}, {"filter", "chebyshev1 order 8, 0.05 dB, cutoff 0.8 x new Nyquist, filtfilt"}}},
          {"fit_gravity", fit_gravity},
          {"fit_offset", fit_offset}};
}

const ParameterEstimate& InverseDynamicsFit::parameter(const std::string& name) const {
  return find_parameter(parameters, name, "idim");
}

InverseDynamicsFit inverse_dynamics_fit(const MotionLog& log, int joint, const InverseDynamicsOptions& options) {
  const Regression r = regression(log, joint, options);
  const long rows = r.x.rows(), p = r.x.cols();
  require(rows > p, "idim: " + std::to_string(rows) + " rows after decimation, fewer than the parameters");
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(r.x);
  if (qr.rank() < p) {
    throw std::runtime_error("idim: joint " + std::to_string(joint) + ": the regressor has rank " +
                             std::to_string(qr.rank()) + " < " + std::to_string(p) +
                             " (a column is a combination of the others); excite the joint more, or fit fewer terms");
  }
  const Eigen::VectorXd theta = qr.solve(r.y);
  const Eigen::VectorXd residual = r.y - r.x * theta;
  const double variance = residual.squaredNorm() / static_cast<double>(rows - p);
  const Eigen::MatrixXd covariance = variance * (r.x.transpose() * r.x).ldlt().solve(Eigen::MatrixXd::Identity(p, p));
  InverseDynamicsFit fit;
  fit.joint = joint;
  fit.rows = rows;
  fit.relative_error = residual.norm() / r.y.norm();
  for (long i = 0; i < p; ++i) {
    fit.parameters.push_back(
        {r.names[static_cast<std::size_t>(i)], theta[i], std::sqrt(covariance(i, i)), true, std::nullopt});
  }
  return fit;
}

double inverse_dynamics_relative_error(const MotionLog& log, const InverseDynamicsFit& fit,
                                       const InverseDynamicsOptions& options) {
  const Regression r = regression(log, fit.joint, options);
  require(static_cast<std::size_t>(r.x.cols()) == fit.parameters.size(),
          "idim: the fit has " + std::to_string(fit.parameters.size()) + " parameters, the options give " +
              std::to_string(r.x.cols()) + " columns");
  Eigen::VectorXd theta(r.x.cols());
  for (long i = 0; i < r.x.cols(); ++i) theta[i] = fit.parameter(r.names[static_cast<std::size_t>(i)]).value;
  return (r.y - r.x * theta).norm() / r.y.norm();
}

nlohmann::json to_json(const InverseDynamicsFit& fit) {
  nlohmann::json params = nlohmann::json::object();
  for (const ParameterEstimate& p : fit.parameters) {
    params[p.name] = {{"value", p.value}, {"standard_error", p.standard_error}};
  }
  return {{"joint", fit.joint}, {"parameters", params}, {"rows", fit.rows}, {"relative_error", fit.relative_error}};
}

}  // namespace stobench
