#pragma once
// Derivative-free minimization: the Nelder–Mead simplex method (Nelder and Mead, Computer Journal
// 7(4), 1965), with the standard coefficients and the tie-breaking of Lagarias, Reeds, Wright and
// Wright, SIAM J. Optim. 9(1), 1998: reflection 1, expansion 2, contraction 1/2, shrink 1/2.
//
// The simplex method converges to a local minimum at best (and can stall on a non-stationary point,
// McKinnon 1998), so the search restarts from its best point with a fresh simplex; the restart
// simplices are drawn from the SplitMix64 stream of `seed`, so a search is a pure function of
// (f, x0, options). A non-finite f (NaN, ±inf) counts as +inf: the point is infeasible.
// When the first simplex is flat (every vertex as good as x0: a plateau, e.g. a penalty for every
// run of a tuned estimator), the search probes x0 ± 2^m·initial_step along each axis and along
// the diagonal, m = 0..4, and starts from the best point once one is better: the simplex method
// alone would only shrink there.

#include <cstdint>
#include <functional>
#include <vector>

namespace stobench {

struct NelderMeadOptions {
  double initial_step = 0.5;  ///< edge of the first simplex along each coordinate (> 0)
  int max_evaluations = 200;  ///< budget over every restart (checked between iterations)
  int restarts = 2;           ///< fresh simplices around the best point after the first search
  double x_tolerance = 1e-2;  ///< converged when every vertex is this close to the best (inf-norm) ...
  double f_tolerance = 1e-4;  ///< ... and every value is within f_tolerance·(1 + |f_best|) of it
  std::uint64_t seed = 1;     ///< of the restart simplices
};

struct NelderMeadResult {
  std::vector<double> x;  ///< the best point evaluated
  double value = 0.0;     ///< f(x)
  int evaluations = 0;
  int searches = 0;  ///< the first search plus the restarts that ran within the budget
};

/// Minimizes f from x0 (non-empty); throws std::invalid_argument on bad options.
NelderMeadResult minimize_nelder_mead(const std::function<double(const std::vector<double>&)>& f,
                                      const std::vector<double>& x0, const NelderMeadOptions& options);

}  // namespace stobench
