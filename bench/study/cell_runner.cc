#include "bench/study/cell_runner.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <type_traits>
#include <variant>

#include "bench/io/json_reader.h"
#include "bench/io/trace_csv.h"
#include "bench/metrics/estimate_metrics.h"
#include "bench/metrics/truth_reference.h"
#include "bench/registry/estimator_set.h"
#include "bench/registry/plant_registry.h"
#include "bench/study/recorded_run.h"
#include "bench/study/replicated_model.h"
#include "stobench/estimators/parameter_checks.h"
#include "stobench/estimators/sign.h"
#include "stobench/plants/nominal_model.h"

namespace stobench {
namespace {

/// The outcome of a run whose estimate diverged: no metric, only the facts.
EstimatorOutcome diverged_outcome(const EstimatorSpec& spec, const CaseSpec& c, std::size_t steps, double elapsed_ns) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  EstimatorOutcome out;
  out.label = spec.label;
  out.diverged = true;
  for (auto [metrics, band] : {std::pair{&out.position, c.position_band}, std::pair{&out.velocity, c.velocity_band}}) {
    *metrics = ErrorMetrics{.band = band,
                            .min_dwell = c.min_dwell,
                            .convergence_time = std::nullopt,
                            .peak = kNaN,
                            .max_after_convergence = kNaN,
                            .rms_after_convergence = kNaN};
  }
  if (c.accuracy_window_start) out.max_position_error_in_window = out.max_velocity_error_in_window = kNaN;
  if (c.window) out.position_in_window = out.velocity_in_window = WindowErrors{kNaN, kNaN};
  out.chattering = kNaN;
  out.steps = static_cast<long>(steps);
  out.ns_per_step = elapsed_ns / static_cast<double>(steps);
  return out;
}

/// Sets out's window metrics (the maxima from CaseSpec::accuracy_window_start, the errors over
/// CaseSpec::window) when the case asks for them, from the errors e1, e2 at the sample times t.
void set_window_metrics(const CaseSpec& c, std::span<const double> t, std::span<const double> e1,
                        std::span<const double> e2, EstimatorOutcome& out) {
  if (c.accuracy_window_start) {
    out.max_position_error_in_window = max_error_from(t, e1, *c.accuracy_window_start);
    out.max_velocity_error_in_window = max_error_from(t, e2, *c.accuracy_window_start);
  }
  if (c.window) {
    out.position_in_window = window_errors(t, e1, c.window->first, c.window->second);
    out.velocity_in_window = window_errors(t, e2, c.window->first, c.window->second);
  }
}

ErrorBands bands_of(const CaseSpec& c) {
  return {.position = c.position_band, .velocity = c.velocity_band, .min_dwell = c.min_dwell};
}

/// The outcome of one estimator from the metrics of its n estimates (estimate_metrics.h;
/// diverged when the estimate left every scale) and, when the case asks for window metrics, its
/// error signals e1, e2; elapsed_ns is the time its steps took.
EstimatorOutcome outcome_of(const EstimatorSpec& spec, const CaseSpec& c, const TruthReference& reference,
                            const EstimateMetrics& metrics, std::span<const double> e1, std::span<const double> e2,
                            std::size_t n, double elapsed_ns) {
  if (metrics.diverged) return diverged_outcome(spec, c, n, elapsed_ns);
  EstimatorOutcome out;
  out.label = spec.label;
  out.position = metrics.position;
  out.velocity = metrics.velocity;
  out.chattering = metrics.chattering;
  set_window_metrics(c, reference.t, e1, e2, out);
  out.steps = static_cast<long>(n);
  out.ns_per_step = elapsed_ns / static_cast<double>(n);
  return out;
}

/// The outcome of one estimator from its estimates x̂(t_k) against the truth x(t_k) at the samples'
/// times (outcome_of); reference is what the metrics take from the truth (shared by the
/// estimators of a true-state cell). The window metrics, when the case asks for them, take the
/// error signals from workspace.
template <int N>
EstimatorOutcome evaluate_estimates(const EstimatorSpec& spec, const CaseSpec& c, const TruthReference& reference,
                                    const std::vector<Estimate<N>>& truth, const std::vector<Estimate<N>>& estimates,
                                    double elapsed_ns, CellWorkspace& workspace) {
  const std::size_t n = truth.size();
  std::vector<double>& e1 = workspace.e1;
  std::vector<double>& e2 = workspace.e2;
  if (has_window_metrics(c)) {
    e1.resize(n);
    e2.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      e1[k] = position_error(truth[k], estimates[k]);
      e2[k] = velocity_error(truth[k], estimates[k]);
    }
  }
  return outcome_of(spec, c, reference, estimate_metrics<N>(reference, truth, estimates, bands_of(c)), e1, e2, n,
                    elapsed_ns);
}

/// Appends value(k) for every stride-th k < n to trace as column name, in a vector sized once.
template <class Value>
void add_trace_column(CellTrace& trace, std::string name, std::size_t n, Value value) {
  const std::size_t stride = static_cast<std::size_t>(std::max(1, trace.stride));
  std::vector<double> column((n + stride - 1) / stride);
  for (std::size_t i = 0; i < column.size(); ++i) column[i] = value(i * stride);
  trace.names.push_back(std::move(name));
  trace.columns.push_back(std::move(column));
}

/// The positions and velocities of x as trace columns PREFIX+q, PREFIX+qdot (per coordinate).
template <int N>
void add_trace_states(CellTrace& trace, const std::string& prefix, const char* q, const char* qdot,
                      const std::vector<Estimate<N>>& x) {
  for (int j = 0; j < N; ++j)
    add_trace_column(trace, prefix + coordinate_column(q, j, N), x.size(), [&](std::size_t k) { return x[k].q[j]; });
  for (int j = 0; j < N; ++j) {
    add_trace_column(trace, prefix + coordinate_column(qdot, j, N), x.size(),
                     [&](std::size_t k) { return x[k].qdot[j]; });
  }
}

template <int N>
void add_trace_time(CellTrace& trace, const std::vector<Sample<N>>& samples) {
  add_trace_column(trace, "t", samples.size(), [&](std::size_t k) { return samples[k].t; });
}

/// A worker's buffers for plants of N coordinates (CellWorkspace::buffers).
template <int N>
struct TypedBuffers {
  std::vector<Sample<N>> samples;
  std::vector<Estimate<N>> estimates;
  TruthReference reference;
};

/// What every estimator of a cell is fed when the controller sees the true state, and what their
/// metrics take from the truth, computed once for all of them.
template <int N>
struct TrueStateRun {
  const std::vector<Sample<N>>* samples;
  const std::vector<Estimate<N>>* truth;
  const TruthReference* reference;
};

/// The TruthReference of a run's samples and truth, computed into `into`.
template <int N>
const TruthReference& truth_reference_of(const std::vector<Sample<N>>& samples, const std::vector<Estimate<N>>& truth,
                                         TruthReference& into) {
  compute_truth_reference<N>([&](std::size_t k) { return samples[k].t; }, truth, into);
  return into;
}

/// The truth of a grid point that its replicates share (TruthCache), with what their metrics take
/// from it: the sample times are the grid point's whatever the seed, so it is computed once per
/// grid point, not once per cell.
template <int N>
struct GridTruth {
  SampledRun<N> run;
  TruthReference reference;
};

/// Steps e (reset) over samples, handing store(k, x̂(t_k)) each estimate, and returns the time
/// the steps took [ns]; a set stop request ends it with RunStopped.
template <class E, int N, class Store>
double step_over(E& e, const std::vector<Sample<N>>& samples, Store store, const StopRequest& stop) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  // In blocks, so that the step loop itself carries no check of the stop request.
  for (std::size_t begin = 0; begin < samples.size(); begin += StopRequest::kSamplesBetweenChecks) {
    stop.throw_if_requested();
    const std::size_t end = std::min(samples.size(), begin + StopRequest::kSamplesBetweenChecks);
    for (std::size_t k = begin; k < end; ++k) store(k, e.step(samples[k]));
  }
  return std::chrono::duration<double, std::nano>(Clock::now() - start).count();
}

/// One estimator stepped over the samples of a true-state run, and its outcome. It depends on the
/// estimators' model only, not on the plant, so the plants of one model family
/// (bench/registry/plant_registry.h) share its instantiations.
template <NominalModel Model>
EstimatorOutcome run_on_samples(const EstimatorSpec& spec, const CaseSpec& c, AnyEstimator<Model>& estimator,
                                const TrueStateRun<Model::kDim>& run, CellWorkspace& workspace, CellTrace* trace,
                                const StopRequest& stop) {
  constexpr int N = Model::kDim;
  return std::visit(
      [&](auto& e) {
        const std::vector<Sample<N>>& samples = *run.samples;
        std::vector<Estimate<N>>& estimates = workspace.buffers<TypedBuffers<N>>().estimates;
        estimates.resize(samples.size());
        e.reset(initial_estimate_of<N>(spec, samples.front().y));
        const double ns = step_over(
            e, samples, [&](std::size_t k, const Estimate<N>& x) { estimates[k] = x; }, stop);
        EstimatorOutcome out = evaluate_estimates<N>(spec, c, *run.reference, *run.truth, estimates, ns, workspace);
        if (trace) add_trace_states<N>(*trace, spec.label + ":", "q_hat", "qdot_hat", estimates);
        out.rejected_measurements = e.rejected_measurements();
        out.implicit_fallbacks = implicit_fallbacks_of(e);
        return out;
      },
      estimator);
}

/// Runs run(), an estimator's steps: one that fails at run time (the implicit scheme's fixed
/// point, say) stops the study with its message, prefixed by its place in the scenario.
template <class Run>
void with_run_time_context(const EstimatorSpec& spec, Run run) {
  try {
    run();
  } catch (const JsonInputError&) {
    throw;
  } catch (const std::invalid_argument& error) {
    throw JsonInputError(spec.path, "(" + spec.name + ", at run time) " + error.what());
  }
}

/// Whether the cells of a case share their grid point's truth (TruthCache): the controller sees
/// the true state and the sampling has no jitter, so the seed drives only the sensor (the input
/// disturbance is deterministic).
bool truth_is_the_grid_points(const CaseSpec& c) {
  return c.feedback == ControllerFeedback::kTrueState && c.sampling.sensor.jitter_fraction == 0.0;
}

/// The truth of grid point grid_index, simulated by the first of its cells to ask (truth_is_the_grid_points).
template <class Plant, class Controller>
std::shared_ptr<const GridTruth<Plant::kDim>> grid_truth_of(const CaseSpec& c, const Plant& plant,
                                                            const Controller& controller, int grid_index,
                                                            TruthCache& truth_cache, const StopRequest& stop) {
  constexpr int N = Plant::kDim;
  return truth_cache.get<GridTruth<N>>(grid_index, [&] {
    GridTruth<N> g{simulate_sampled(plant, controller, initial_state<N>(c), c.sampling, stop), {}};
    truth_reference_of<N>(g.run.samples, g.run.truth, g.reference);
    return g;
  });
}

/// A cell's samples on a shared truth: its own sensor (options, with the cell's seed) applied
/// measurement by measurement as in the sampling loop (plants/sampled_run.h), so they are the
/// samples simulate_sampled would give with that seed; store(k, sample k) keeps them.
template <int N, class Store>
void measure_on_truth(const SampledRun<N>& truth, const SensorOptions& options, Store store) {
  Sensor<N> sensor(options);
  for (std::size_t k = 0; k < truth.samples.size(); ++k) {
    const Sample<N>& s = truth.samples[k];
    store(k, Sample<N>{s.t, sensor.measure(truth.sample_instants[k], truth.truth[k].q), s.u});
  }
}

template <class Plant, class Controller>
CellResult run_typed(const CaseSpec& c, const Plant& plant, const Controller& controller, int grid_index,
                     std::uint64_t seed, TruthCache* truth_cache, CellWorkspace& workspace, CellTrace* trace,
                     const StopRequest& stop) {
  constexpr int N = Plant::kDim;
  using Model = PlantNominalModel<ModelPlantOf<Plant>>;
  using Clock = std::chrono::steady_clock;
  const Estimate<N> x0 = initial_state<N>(c);
  // Every random draw of the run (noise, jitter) comes from the cell's seed, so replicates differ
  // and a rerun is identical.
  SamplingOptions sampling = c.sampling;
  sampling.sensor.seed = seed;
  CellResult cell;
  TypedBuffers<N>& buffers = workspace.buffers<TypedBuffers<N>>();
  std::optional<TrueStateRun<N>> shared;
  std::optional<SampledRun<N>> own_run;
  std::shared_ptr<const GridTruth<N>> grid_truth;
  if (c.feedback == ControllerFeedback::kTrueState) {
    if (truth_cache && truth_is_the_grid_points(c)) {
      grid_truth = grid_truth_of(c, plant, controller, grid_index, *truth_cache, stop);
      const SampledRun<N>& grid_run = grid_truth->run;
      buffers.samples.resize(grid_run.samples.size());
      measure_on_truth<N>(grid_run, sampling.sensor,
                          [&](std::size_t k, const Sample<N>& s) { buffers.samples[k] = s; });
      shared = TrueStateRun<N>{&buffers.samples, &grid_run.truth, &grid_truth->reference};
    } else {
      own_run = simulate_sampled(plant, controller, x0, sampling, stop);
      shared = TrueStateRun<N>{&own_run->samples, &own_run->truth,
                               &truth_reference_of<N>(own_run->samples, own_run->truth, buffers.reference)};
    }
    if (trace) {
      add_trace_time<N>(*trace, *shared->samples);
      add_trace_states<N>(*trace, "", "q", "qdot", *shared->truth);
    }
  }
  for (const EstimatorSpec& spec : c.estimators) {
    AnyEstimator<Model> estimator =
        make_estimator(spec.name, spec.params, model_of(plant, spec), sampling.delta, spec.path);
    with_run_time_context(spec, [&] {
      if (shared) {
        cell.estimators.push_back(run_on_samples(spec, c, estimator, *shared, workspace, trace, stop));
      } else {
        cell.estimators.push_back(std::visit(
            [&](auto& e) {
              const Estimate<N> xhat0 = initial_estimate_of<N>(spec, x0.q);  // y(0) = q(0) before any noise
              const auto start = Clock::now();
              SampledRun<N> run = simulate_with_estimate_feedback(plant, controller, x0, sampling, e, xhat0, stop);
              const double ns = std::chrono::duration<double, std::nano>(Clock::now() - start).count();
              EstimatorOutcome out =
                  evaluate_estimates<N>(spec, c, truth_reference_of<N>(run.samples, run.truth, buffers.reference),
                                        run.truth, run.fed_back, ns, workspace);
              if (trace) {  // each estimator closes its own loop, so each has its own truth
                if (trace->names.empty()) add_trace_time<N>(*trace, run.samples);
                add_trace_states<N>(*trace, spec.label + ":", "q", "qdot", run.truth);
                add_trace_states<N>(*trace, spec.label + ":", "q_hat", "qdot_hat", run.fed_back);
              }
              out.rejected_measurements = e.rejected_measurements();
              out.implicit_fallbacks = implicit_fallbacks_of(e);
              return out;
            },
            estimator));
      }
    });
    cell.estimators.back().params = estimator_params(estimator);
  }
  return cell;
}

/// A worker's buffers for a block of K replicates of a one-coordinate plant: sample k of every
/// lane (replicate) in one Sample<K>, and each lane's error signals when the case asks for window
/// metrics (its other metrics are taken as the estimates come, EstimateMetricsPass).
template <int K>
struct ReplicateBlock {
  std::vector<Sample<K>> samples;
  std::array<std::vector<double>, K> e1, e2;
};

/// Whether the lanes of an estimator on a ReplicatedModel compute what it computes on each
/// replicate alone: every estimator treats decoupled coordinates independently, except the
/// implicit super-twisting scheme (and Levant's differentiator on it), whose fixed-point
/// iteration stops when every coordinate has converged, so one lane's iterations depend on the
/// others'.
template <class E>
bool steps_lanes_independently(const E& e) {
  if constexpr (requires { e.discretization(); }) {
    return e.discretization() != Discretization::kImplicit;
  } else if constexpr (requires { e.super_twisting(); }) {
    return steps_lanes_independently(e.super_twisting());
  } else {
    return true;
  }
}

/// An estimator's JSON parameters for one coordinate as those of a ReplicatedModel's K: a vector
/// parameter of one coordinate (an array of one number) becomes that number, which the factory
/// applies to every coordinate (bench/registry/estimator_set.h); the rest is unchanged.
nlohmann::json one_value_per_replicate(const nlohmann::json& params) {
  nlohmann::json out = params;
  for (nlohmann::json& value : out) {
    if (value.is_array() && value.size() == 1) value = nlohmann::json(value[0]);
  }
  return out;
}

/// The estimator of spec on a ReplicatedModel<Model, K> stepped over the block's lanes, and the
/// outcome of each of the first `lanes` (the others repeat the last replicate and are dropped),
/// appended to cells[r].
template <NominalModel Model, int K>
void run_lanes(const EstimatorSpec& spec, const CaseSpec& c, const Model& model, const GridTruth<1>& truth,
               ReplicateBlock<K>& block, int lanes, const StopRequest& stop, std::vector<CellResult>& cells) {
  AnyEstimator<ReplicatedModel<Model, K>> batch = make_estimator(
      spec.name, one_value_per_replicate(spec.params), ReplicatedModel<Model, K>(model), c.sampling.delta, spec.path);
  std::visit(
      [&](auto& e) {
        const std::vector<Sample<K>>& samples = block.samples;
        Estimate<K> x0;
        for (int r = 0; r < K; ++r) {
          const Estimate<1> lane_x0 = initial_estimate_of<1>(spec, Vec<1>(samples.front().y[r]));
          x0.q[r] = lane_x0.q[0];
          x0.qdot[r] = lane_x0.qdot[0];
        }
        e.reset(x0);
        const std::size_t n = samples.size();
        const std::vector<Estimate<1>>& x = truth.run.truth;
        const double limit = truth.reference.divergence_limit;
        const bool windows = has_window_metrics(c);
        std::vector<EstimateMetricsPass<1>> passes(static_cast<std::size_t>(lanes),
                                                   EstimateMetricsPass<1>(bands_of(c)));
        if (windows) {
          for (int r = 0; r < lanes; ++r) {
            block.e1[r].resize(n);
            block.e2[r].resize(n);
          }
        }
        // Each lane's metrics from its estimate as it comes: no lane's estimates are kept.
        const double ns = step_over(
            e, samples,
            [&](std::size_t k, const Estimate<K>& xhat) {
              for (int r = 0; r < lanes; ++r) {
                const Estimate<1> lane{Vec<1>(xhat.q[r]), Vec<1>(xhat.qdot[r])};
                passes[static_cast<std::size_t>(r)].add(x[k], lane, limit);
                if (windows) {
                  block.e1[r][k] = position_error(x[k], lane);
                  block.e2[r][k] = velocity_error(x[k], lane);
                }
              }
            },
            stop);
        for (int r = 0; r < lanes; ++r) {
          EstimatorOutcome out =
              outcome_of(spec, c, truth.reference, passes[static_cast<std::size_t>(r)].metrics(truth.reference),
                         block.e1[r], block.e2[r], n, ns / K);
          // Both are 0 in every lane: a block is stepped together only when the screen accepts
          // all its samples, and never with the implicit scheme.
          out.rejected_measurements = e.rejected_measurements();
          out.implicit_fallbacks = implicit_fallbacks_of(e);
          out.lanes = K;
          cells[static_cast<std::size_t>(r)].estimators.push_back(std::move(out));
        }
      },
      batch);
}

/// run_replicates for a plant and controller and at most kReplicateLanes replicates: the block
/// path where it applies, else each cell alone.
template <class Plant, class Controller>
std::vector<CellResult> run_replicates_typed(const CaseSpec& c, const Plant& plant, const Controller& controller,
                                             int grid_index, std::span<const ReplicateSeed> replicates,
                                             TruthCache* truth_cache, CellWorkspace& workspace,
                                             const StopRequest& stop) {
  constexpr int N = Plant::kDim;
  constexpr int K = kReplicateLanes;
  const int lanes = static_cast<int>(replicates.size());
  const auto one_by_one = [&] {
    std::vector<CellResult> cells;
    for (const ReplicateSeed& r : replicates) {
      cells.push_back(run_typed(c, plant, controller, grid_index, r.seed, truth_cache, workspace, nullptr, stop));
    }
    return cells;
  };
  if constexpr (N != 1) {
    return one_by_one();
  } else {
    if (lanes < 2 || !truth_cache || !replicates_step_together(c)) return one_by_one();
    using Model = PlantNominalModel<ModelPlantOf<Plant>>;
    const std::shared_ptr<const GridTruth<1>> truth =
        grid_truth_of(c, plant, controller, grid_index, *truth_cache, stop);
    const std::size_t n = truth->run.samples.size();
    ReplicateBlock<K>& block = workspace.buffers<ReplicateBlock<K>>();
    block.samples.resize(n);
    bool every_sample_accepted = true;
    for (int r = 0; r < K; ++r) {
      if (r < lanes) {
        SensorOptions sensor = c.sampling.sensor;
        sensor.seed = replicates[static_cast<std::size_t>(r)].seed;
        MeasurementScreen screen;
        measure_on_truth<1>(truth->run, sensor, [&](std::size_t k, const Sample<1>& s) {
          block.samples[k].t = s.t;
          block.samples[k].y[r] = s.y[0];
          block.samples[k].u[r] = s.u[0];
          every_sample_accepted = screen.accepts(s.y) && every_sample_accepted;
        });
      } else {
        for (Sample<K>& s : block.samples) {
          s.y[r] = s.y[lanes - 1];
          s.u[r] = s.u[lanes - 1];
        }
      }
    }
    std::vector<CellResult> cells(static_cast<std::size_t>(lanes));
    for (const EstimatorSpec& spec : c.estimators) {
      const Model model = model_of(plant, spec);
      AnyEstimator<Model> estimator = make_estimator(spec.name, spec.params, model, c.sampling.delta, spec.path);
      with_run_time_context(spec, [&] {
        if (every_sample_accepted &&
            std::visit([](const auto& e) { return steps_lanes_independently(e); }, estimator)) {
          run_lanes<Model, K>(spec, c, model, *truth, block, lanes, stop, cells);
          return;
        }
        std::vector<Sample<1>>& samples = workspace.buffers<TypedBuffers<1>>().samples;
        samples.resize(n);
        for (int r = 0; r < lanes; ++r) {
          for (std::size_t k = 0; k < n; ++k)
            samples[k] = {block.samples[k].t, Vec<1>(block.samples[k].y[r]), Vec<1>(block.samples[k].u[r])};
          const TrueStateRun<1> run{&samples, &truth->run.truth, &truth->reference};
          cells[static_cast<std::size_t>(r)].estimators.push_back(
              run_on_samples(spec, c, estimator, run, workspace, nullptr, stop));
        }
      });
      const nlohmann::json params = estimator_params(estimator);
      for (CellResult& cell : cells) cell.estimators.back().params = params;
    }
    return cells;
  }
}

}  // namespace

void set_error_metrics(const CaseSpec& c, std::span<const double> t, std::span<const double> e1,
                       std::span<const double> e2, EstimatorOutcome& out) {
  out.position = compute_error_metrics(t, e1, c.position_band, c.min_dwell);
  out.velocity = compute_error_metrics(t, e2, c.velocity_band, c.min_dwell);
  set_window_metrics(c, t, e1, e2, out);
}

namespace {

/// run_on_recorded for the estimators' model type of the case's plant.
template <NominalModel Model>
RecordedEstimates run_recorded_typed(const CaseSpec& c, const EstimatorSpec& spec, const Model& model,
                                     const RecordedSamples& recorded) {
  constexpr int N = Model::kDim;
  using Clock = std::chrono::steady_clock;
  const std::size_t n = recorded.t->size();
  require(static_cast<int>(recorded.y->size()) == N && static_cast<int>(recorded.u->size()) == N,
          "the samples have " + std::to_string(recorded.y->size()) + " joint(s), the plant at " + c.plant_path + " " +
              std::to_string(N));
  std::vector<Sample<N>> samples(n);
  for (std::size_t k = 0; k < n; ++k) {
    samples[k].t = (*recorded.t)[k];
    for (int j = 0; j < N; ++j) {
      samples[k].y[j] = (*recorded.y)[j][k];
      samples[k].u[j] = (*recorded.u)[j][k];
    }
  }
  AnyEstimator<Model> estimator = make_estimator(spec.name, spec.params, model, c.sampling.delta, spec.path);
  RecordedEstimates out;
  out.params = estimator_params(estimator);
  std::vector<Estimate<N>> estimates(n);
  std::vector<Vec<N>> unknown;
  double elapsed_ns = 0.0;
  with_run_time_context(spec, [&] {
    std::visit(
        [&](auto& e) {
          using E = std::decay_t<decltype(e)>;
          constexpr bool kInjection = std::is_same_v<E, SuperTwistingObserver<Model>>;
          constexpr bool kFrictionState = std::is_same_v<E, ExtendedKalmanFilter<Model, true>>;
          if constexpr (kInjection || kFrictionState) unknown.resize(n);
          SignFunction sign = SignFunction::exact();
          if constexpr (kFrictionState) sign = SignFunction::tanh(spec.params.at("friction_sign_width").get<double>());
          e.reset(initial_estimate_of<N>(spec, samples.front().y));
          const auto start = Clock::now();
          for (std::size_t k = 0; k < n; ++k) {
            estimates[k] = e.step(samples[k]);
            if constexpr (kInjection) unknown[k] = e.equivalent_injection();
            if constexpr (kFrictionState) {
              const Vec<N> level = e.friction_level();
              for (int j = 0; j < N; ++j) unknown[k][j] = -level[j] * sign(estimates[k].qdot[j]);
            }
          }
          elapsed_ns = std::chrono::duration<double, std::nano>(Clock::now() - start).count();
          out.rejected_measurements = e.rejected_measurements();
        },
        estimator);
  });
  out.ns_per_step = elapsed_ns / static_cast<double>(n);
  out.q_hat.assign(N, std::vector<double>(n));
  out.qdot_hat.assign(N, std::vector<double>(n));
  if (!unknown.empty()) out.unknown_acceleration_hat.assign(N, std::vector<double>(n));
  for (std::size_t k = 0; k < n; ++k) {
    for (int j = 0; j < N; ++j) {
      out.q_hat[j][k] = estimates[k].q[j];
      out.qdot_hat[j][k] = estimates[k].qdot[j];
      if (!unknown.empty()) out.unknown_acceleration_hat[j][k] = unknown[k][j];
    }
  }
  if (recorded.reference_velocity) {
    // The truth, as far as a record knows it: the measured position and the reference velocity.
    std::vector<Estimate<N>> truth(n);
    for (std::size_t k = 0; k < n; ++k) {
      for (int j = 0; j < N; ++j) {
        truth[k].q[j] = samples[k].y[j];
        truth[k].qdot[j] = (*recorded.reference_velocity)[j][k];
      }
    }
    CellWorkspace workspace;
    TruthReference reference;
    out.outcome = evaluate_estimates<N>(spec, c, truth_reference_of<N>(samples, truth, reference), truth, estimates,
                                        elapsed_ns, workspace);
  }
  return out;
}

}  // namespace

RecordedEstimates run_on_recorded(const CaseSpec& c, const EstimatorSpec& spec, const RecordedSamples& samples) {
  return visit_plant(c.plant, c.plant_path, [&](const auto& plant) {
    using Model = PlantNominalModel<ModelPlantOf<std::decay_t<decltype(plant)>>>;
    return run_recorded_typed<Model>(c, spec, model_of(plant, spec), samples);
  });
}

bool has_window_metrics(const CaseSpec& c) { return c.accuracy_window_start || c.window; }

bool replicates_step_together(const CaseSpec& c) { return c.q0.size() == 1 && truth_is_the_grid_points(c); }

std::vector<CellResult> run_replicates(const CaseSpec& spec, int grid_index, std::span<const ReplicateSeed> replicates,
                                       TruthCache* truth_cache, CellWorkspace* workspace, const StopRequest& stop) {
  CellWorkspace local;
  CellWorkspace& w = workspace ? *workspace : local;
  std::vector<CellResult> cells;
  for (std::size_t begin = 0; begin < replicates.size(); begin += kReplicateLanes) {
    const std::span<const ReplicateSeed> block =
        replicates.subspan(begin, std::min<std::size_t>(kReplicateLanes, replicates.size() - begin));
    std::vector<CellResult> done = visit_plant(spec.plant, spec.plant_path, [&](const auto& plant) {
      return run_replicates_typed(spec, plant, make_controller(spec.controller, spec.controller_path, plant),
                                  grid_index, block, truth_cache, w, stop);
    });
    for (std::size_t i = 0; i < done.size(); ++i) {
      done[i].grid_index = grid_index;
      done[i].replicate = block[i].replicate;
      done[i].seed = block[i].seed;
      cells.push_back(std::move(done[i]));
    }
  }
  return cells;
}

CellResult run_cell(const CaseSpec& spec, int grid_index, int replicate, std::uint64_t seed, TruthCache* truth_cache,
                    CellWorkspace* workspace, CellTrace* trace, const StopRequest& stop) {
  if (trace) {
    trace->names.clear();
    trace->columns.clear();
  }
  CellWorkspace local;
  CellWorkspace& w = workspace ? *workspace : local;
  CellResult cell = visit_plant(spec.plant, spec.plant_path, [&](const auto& plant) {
    return run_typed(spec, plant, make_controller(spec.controller, spec.controller_path, plant), grid_index, seed,
                     truth_cache, w, trace, stop);
  });
  cell.grid_index = grid_index;
  cell.replicate = replicate;
  cell.seed = seed;
  return cell;
}

}  // namespace stobench
