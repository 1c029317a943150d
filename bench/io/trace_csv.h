#pragma once
// The trace of one run as CSV: t, q, qdot, q_hat, qdot_hat (columns get a _k suffix per
// coordinate when n > 1), full double precision, so any tool can read and recompute from it.

#include <span>
#include <sstream>
#include <string>

#include "stobench/estimators/types.h"

namespace stobench {

/// Every stride-th sample (stride >= 1) of a run with the truth x and the estimate x_hat.
template <int N>
std::string trace_csv(std::span<const double> t, std::span<const Estimate<N>> x, std::span<const Estimate<N>> x_hat,
                      int stride = 1) {
  std::ostringstream out;
  out.precision(17);
  const auto header = [&](const char* name) {
    for (int j = 0; j < N; ++j) out << ',' << name << (N > 1 ? "_" + std::to_string(j) : std::string());
  };
  out << 't';
  header("q");
  header("qdot");
  header("q_hat");
  header("qdot_hat");
  out << '\n';
  for (std::size_t k = 0; k < t.size(); k += static_cast<std::size_t>(stride)) {
    out << t[k];
    for (int j = 0; j < N; ++j) out << ',' << x[k].q[j];
    for (int j = 0; j < N; ++j) out << ',' << x[k].qdot[j];
    for (int j = 0; j < N; ++j) out << ',' << x_hat[k].q[j];
    for (int j = 0; j < N; ++j) out << ',' << x_hat[k].qdot[j];
    out << '\n';
  }
  return out.str();
}

}  // namespace stobench
