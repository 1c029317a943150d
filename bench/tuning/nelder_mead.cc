#include "bench/tuning/nelder_mead.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bench/study/scenario.h"
#include "stobench/estimators/parameter_checks.h"

namespace stobench {
namespace {

using Point = std::vector<double>;

/// Plateau probes reach 2^kPlateauDoublings initial steps from x0 (e^8 ≈ 3000 in a log-parameter
/// at the default step 0.5).
constexpr int kPlateauDoublings = 4;

struct Vertex {
  Point x;
  double f;
};

/// a + s·(b − a)
Point along(const Point& a, const Point& b, double s) {
  Point out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out[i] = a[i] + s * (b[i] - a[i]);
  return out;
}

class Search {
 public:
  Search(const std::function<double(const Point&)>& f, const NelderMeadOptions& o) : f_(f), o_(o) {}

  Vertex evaluate(Point x) {
    ++evaluations_;
    const double v = f_(x);
    Vertex out{std::move(x), std::isfinite(v) ? v : std::numeric_limits<double>::infinity()};
    if (out.f < best_.f || best_.x.empty()) best_ = out;
    return out;
  }

  bool budget_left() const { return evaluations_ < o_.max_evaluations; }

  /// Every vertex as good as the first, to the convergence test's f tolerance.
  bool flat(const std::vector<Vertex>& s) const {
    for (const Vertex& v : s) {
      if (!(std::abs(v.f - s[0].f) <= o_.f_tolerance * (1.0 + std::abs(s[0].f)))) return false;
    }
    return true;
  }

  /// One simplex search from the given vertices (n + 1 of them).
  void run(std::vector<Vertex> s) {
    const std::size_t n = s.size() - 1;
    // Stable: among equal values the older vertex ranks first (Lagarias et al., Section 2).
    const auto order = [&] {
      std::stable_sort(s.begin(), s.end(), [](const Vertex& a, const Vertex& b) { return a.f < b.f; });
    };
    order();
    while (budget_left() && !converged(s)) {
      Point centroid(n, 0.0);
      for (std::size_t v = 0; v < n; ++v) {
        for (std::size_t i = 0; i < n; ++i) centroid[i] += s[v].x[i] / static_cast<double>(n);
      }
      Vertex& worst = s[n];
      // Reflection x_r = c + (c − x_w), then expansion x_e = c + 2 (c − x_w).
      Vertex r = evaluate(along(centroid, worst.x, -1.0));
      if (r.f < s[0].f) {
        Vertex e = evaluate(along(centroid, worst.x, -2.0));
        worst = e.f < r.f ? std::move(e) : std::move(r);
      } else if (r.f < s[n - 1].f) {
        worst = std::move(r);
      } else {
        // Contraction, outside (towards x_r) or inside (towards x_w); shrink when it fails.
        const bool outside = r.f < worst.f;
        Vertex c = evaluate(outside ? along(centroid, r.x, 0.5) : along(centroid, worst.x, 0.5));
        if (outside ? c.f <= r.f : c.f < worst.f) {
          worst = std::move(c);
        } else {
          for (std::size_t v = 1; v <= n; ++v) s[v] = evaluate(along(s[0].x, s[v].x, 0.5));
        }
      }
      order();
    }
  }

  const Vertex& best() const { return best_; }
  int evaluations() const { return evaluations_; }

 private:
  bool converged(const std::vector<Vertex>& s) const {
    for (std::size_t v = 1; v < s.size(); ++v) {
      if (!(std::abs(s[v].f - s[0].f) <= o_.f_tolerance * (1.0 + std::abs(s[0].f)))) return false;
      for (std::size_t i = 0; i < s[0].x.size(); ++i) {
        if (std::abs(s[v].x[i] - s[0].x[i]) > o_.x_tolerance) return false;
      }
    }
    return true;
  }

  const std::function<double(const Point&)>& f_;
  const NelderMeadOptions& o_;
  int evaluations_ = 0;
  Vertex best_{{}, std::numeric_limits<double>::infinity()};
};

}  // namespace

NelderMeadResult minimize_nelder_mead(const std::function<double(const std::vector<double>&)>& f,
                                      const std::vector<double>& x0, const NelderMeadOptions& options) {
  if (x0.empty()) throw std::invalid_argument("Nelder-Mead: x0 must have at least one coordinate");
  require_positive(options.initial_step, "Nelder-Mead initial_step");
  require_positive(options.x_tolerance, "Nelder-Mead x_tolerance");
  require_positive(options.f_tolerance, "Nelder-Mead f_tolerance");
  if (options.max_evaluations < static_cast<int>(x0.size()) + 1) {
    throw std::invalid_argument("Nelder-Mead: max_evaluations = " + std::to_string(options.max_evaluations) +
                                "; expected at least n + 1 = " + std::to_string(x0.size() + 1) + " (one simplex)");
  }
  if (options.restarts < 0) {
    throw std::invalid_argument("Nelder-Mead: restarts = " + std::to_string(options.restarts) + "; expected >= 0");
  }
  const std::size_t n = x0.size();
  Search search(f, options);
  NelderMeadResult result;
  std::uint64_t draw = 0;
  // The k-th uniform number in [0, 1) of the seed's SplitMix64 stream (53 high bits).
  const auto uniform = [&] {
    return static_cast<double>(replicate_seed(options.seed, static_cast<int>(draw++)) >> 11) * 0x1p-53;
  };
  const auto simplex_around = [&](const Vertex& first, bool random_edges) {
    std::vector<Vertex> simplex{first};
    for (std::size_t i = 0; i < n; ++i) {
      Point x = first.x;
      // The first simplex is the usual one (+step on each axis); a restart's edges have random
      // signs and lengths in [step/2, 3 step/2), so it probes directions the last search missed.
      double step = options.initial_step;
      if (random_edges) step *= (uniform() < 0.5 ? -1.0 : 1.0) * (0.5 + uniform());
      x[i] += step;
      simplex.push_back(search.evaluate(std::move(x)));
    }
    return simplex;
  };
  for (int k = 0; k <= options.restarts && search.budget_left(); ++k) {
    std::vector<Vertex> simplex = simplex_around(k == 0 ? search.evaluate(x0) : search.best(), k > 0);
    if (k == 0 && search.flat(simplex)) {
      // A plateau (e.g. a penalty for every run): the simplex would only shrink on it. Probe
      // x0 ± 2^m step along each axis and along the diagonal (every coordinate at once: all
      // gains scaled by one factor, in log-parameters), m = 0 .. kPlateauDoublings, and start
      // from the best point once one is better than x0.
      const Vertex start = simplex.front();
      for (int m = 0; m <= kPlateauDoublings && !(search.best().f < start.f) && search.budget_left(); ++m) {
        for (std::size_t d = 0; d < (n > 1 ? n + 1 : n); ++d) {
          for (const double sign : {-1.0, 1.0}) {
            if (m == 0 && sign > 0 && d < n) continue;  // a vertex of the first simplex
            Point x = x0;
            for (std::size_t i = 0; i < n; ++i) {
              if (d == n || d == i) x[i] += sign * std::ldexp(options.initial_step, m);
            }
            search.evaluate(std::move(x));
          }
        }
      }
      if (search.best().f < start.f) simplex = simplex_around(search.best(), false);
    }
    search.run(std::move(simplex));
    ++result.searches;
  }
  result.x = search.best().x;
  result.value = search.best().f;
  result.evaluations = search.evaluations();
  return result;
}

}  // namespace stobench
