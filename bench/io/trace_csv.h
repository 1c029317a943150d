#pragma once
// Time series as columnar CSV: a header of column names, then one line per kept sample, every
// number in full precision (17 significant digits, so a reader gets the doubles back exactly and
// can recompute from them). The one writer of every trace: `paper`'s trace.csv, `estimate`'s
// LABEL_trace.csv and the traces a study keeps of chosen cells.

#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "stobench/estimators/types.h"

namespace stobench {

/// One named column; every column of a trace has the same length.
struct TraceColumn {
  std::string name;
  std::span<const double> values;
};

/// The rows 0, stride, 2·stride, ... (stride >= 1) of the columns. Throws std::invalid_argument when
/// the columns differ in length or a name could not stand in a CSV header (empty, ',', '"', a line break).
inline std::string columns_csv(std::span<const TraceColumn> columns, std::size_t stride = 1) {
  if (stride < 1) throw std::invalid_argument("trace: the stride must be >= 1");
  for (const TraceColumn& c : columns) {
    if (c.name.empty() || c.name.find_first_of(",\"\r\n") != std::string::npos)
      throw std::invalid_argument("trace: column name \"" + c.name + "\" cannot stand in a CSV header");
    if (c.values.size() != columns.front().values.size())
      throw std::invalid_argument("trace: column " + c.name + " has " + std::to_string(c.values.size()) +
                                  " values, column " + columns.front().name + " " +
                                  std::to_string(columns.front().values.size()));
  }
  std::ostringstream out;
  out.precision(17);
  for (std::size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i].name;
  out << '\n';
  const std::size_t rows = columns.empty() ? 0 : columns.front().values.size();
  for (std::size_t k = 0; k < rows; k += stride) {
    for (std::size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i].values[k];
    out << '\n';
  }
  return out.str();
}

/// The name of coordinate j's column of a quantity: "q" for one coordinate, "q_0", "q_1", ... for more.
inline std::string coordinate_column(const std::string& quantity, int j, int coordinates) {
  return coordinates > 1 ? quantity + "_" + std::to_string(j) : quantity;
}

/// Coordinate j of the positions (or, velocity = true, the velocities) of states x, as a column's values.
template <int N>
std::vector<double> state_column(std::span<const Estimate<N>> x, int j, bool velocity) {
  std::vector<double> values(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) values[k] = velocity ? x[k].qdot[j] : x[k].q[j];
  return values;
}

/// The trace of one run: t, q, qdot, q_hat, qdot_hat (per coordinate), every stride-th sample.
template <int N>
std::string trace_csv(std::span<const double> t, std::span<const Estimate<N>> x, std::span<const Estimate<N>> x_hat,
                      int stride = 1) {
  std::vector<std::pair<std::string, std::vector<double>>> states;
  for (auto [name, states_of, velocity] : {std::tuple{"q", x, false}, std::tuple{"qdot", x, true},
                                           std::tuple{"q_hat", x_hat, false}, std::tuple{"qdot_hat", x_hat, true}}) {
    for (int j = 0; j < N; ++j)
      states.emplace_back(coordinate_column(name, j, N), state_column<N>(states_of, j, velocity));
  }
  std::vector<TraceColumn> columns = {{"t", t}};
  for (const auto& [name, values] : states) columns.push_back({name, values});
  return columns_csv(columns, static_cast<std::size_t>(stride));
}

}  // namespace stobench
