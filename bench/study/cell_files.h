#pragma once
// The finished cells of a study on disk, OUT/NAME/cells/g<G>_r<R>.json, and the checks that keep
// a table to one scenario: a cell is used only if it carries the scenario's fingerprint, its file
// is named after it, its grid point and replicate are in the study, its seed is its replicate's
// and its estimators are the scenario's, in order. Anything else is refused with the file's path,
// never silently tabulated.

#include <string>
#include <vector>

#include "bench/study/cell_runner.h"
#include "bench/study/scenario.h"

namespace stobench {

/// A cell's JSON, as its file holds it.
nlohmann::json to_json(const CellResult& cell);
/// Reads a cell's JSON back, checking each field's type and range (errors name path and the
/// JSON path); parse_cell adds the checks against the study.
CellResult cell_from_json(const nlohmann::json& j, const std::string& path);

/// study_dir/cells/g<G>_r<R>.json
std::string cell_file(const std::string& study_dir, int grid, int replicate);

/// study_dir/traces/g<G>_r<R>.csv: the trace of a traced cell (its provenance beside it, as .json).
std::string trace_file(const std::string& study_dir, int grid, int replicate);

/// A cell file's document read and checked against the study (errors name path and the JSON
/// path).
CellResult parse_cell(const nlohmann::json& document, const Scenario& scenario, const std::string& path);

/// A cell read from its file and checked (std::invalid_argument naming the file otherwise).
struct CellOnDisk {
  std::string path;
  CellResult cell;
};

/// Every finished cell in study_dir/cells, in file-name order (files other than *.json are
/// unfinished writes and skipped).
std::vector<CellOnDisk> read_cells(const std::string& study_dir, const Scenario& scenario);

/// The cells of one or more directories as one set, ordered by (grid point, replicate): copies of
/// one cell are kept once if their results agree (their measured step costs may differ), and are
/// an error naming both files if they do not.
std::vector<CellResult> join_cells(std::vector<CellOnDisk> cells);

}  // namespace stobench
