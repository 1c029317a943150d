#include "bench/study/cell_files.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "bench/io/json_document.h"
#include "bench/io/json_reader.h"

namespace stobench {
namespace fs = std::filesystem;
namespace {

std::string cell_name(int grid, int replicate, const char* extension = ".json") {
  char name[64];
  std::snprintf(name, sizeof name, "g%d_r%d%s", grid, replicate, extension);
  return name;
}

/// What two copies of a cell must agree on: everything but the measured step costs.
nlohmann::json reproducible_part(const CellResult& cell) {
  nlohmann::json j = to_json(cell);
  for (nlohmann::json& e : j.at("estimators")) e.erase("ns_per_step");
  return j;
}

}  // namespace

std::string cell_file(const std::string& study_dir, int grid, int replicate) {
  return (fs::path(study_dir) / "cells" / cell_name(grid, replicate)).string();
}

std::string trace_file(const std::string& study_dir, int grid, int replicate) {
  return (fs::path(study_dir) / "traces" / cell_name(grid, replicate, ".csv")).string();
}

CellResult parse_cell(const nlohmann::json& document, const Scenario& s, const std::string& path) {
  const std::string root = path + ": $";
  CellResult cell = cell_from_json(document, root);
  const std::string remedy = "; remove the file and rerun the study to recompute it";
  if (cell.fingerprint != s.fingerprint) {
    throw JsonInputError(root + ".fingerprint", "\"" + cell.fingerprint + "\", but study \"" + s.name +
                                                    "\" has scenario fingerprint \"" + s.fingerprint +
                                                    "\": the cell ran another version of the scenario" + remedy);
  }
  if (cell.grid_index >= static_cast<int>(s.grid.size())) {
    throw JsonInputError(root + ".grid_index", "grid point " + std::to_string(cell.grid_index) + ", but study \"" +
                                                   s.name + "\" has " + std::to_string(s.grid.size()) +
                                                   " grid point(s)" + remedy);
  }
  if (cell.replicate >= s.seed_count) {
    throw JsonInputError(root + ".replicate", "replicate " + std::to_string(cell.replicate) + ", but study \"" +
                                                  s.name + "\" has " + std::to_string(s.seed_count) + " seed(s)" +
                                                  remedy);
  }
  const std::string expected_name = cell_name(cell.grid_index, cell.replicate);
  if (fs::path(path).filename() != expected_name) {
    throw std::invalid_argument(path + ": holds cell (grid point " + std::to_string(cell.grid_index) + ", replicate " +
                                std::to_string(cell.replicate) + "), whose file is " + expected_name +
                                "; a stray copy? remove it");
  }
  const std::uint64_t seed = replicate_seed(s.base_seed, cell.replicate);
  if (cell.seed != seed) {
    throw JsonInputError(root + ".seed", "seed " + std::to_string(cell.seed) + ", but replicate " +
                                             std::to_string(cell.replicate) + " of study \"" + s.name + "\" has seed " +
                                             std::to_string(seed) + remedy);
  }
  if (cell.estimators.size() != s.estimator_labels.size()) {
    throw JsonInputError(root + ".estimators", std::to_string(cell.estimators.size()) + " estimator(s), but study \"" +
                                                   s.name + "\" runs " + std::to_string(s.estimator_labels.size()) +
                                                   remedy);
  }
  for (std::size_t e = 0; e < cell.estimators.size(); ++e) {
    if (cell.estimators[e].label != s.estimator_labels[e]) {
      throw JsonInputError(root + ".estimators[" + std::to_string(e) + "].label",
                           "\"" + cell.estimators[e].label + "\", but estimator " + std::to_string(e) + " of study \"" +
                               s.name + "\" is \"" + s.estimator_labels[e] + "\"" + remedy);
    }
  }
  return cell;
}

std::vector<CellOnDisk> read_cells(const std::string& study_dir, const Scenario& s) {
  std::vector<CellOnDisk> cells;
  const fs::path dir = fs::path(study_dir) / "cells";
  if (!fs::exists(dir)) return cells;
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".json") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  for (const std::string& f : files) cells.push_back({f, parse_cell(read_json_file(f), s, f)});
  return cells;
}

std::vector<CellResult> join_cells(std::vector<CellOnDisk> cells) {
  std::stable_sort(cells.begin(), cells.end(), [](const CellOnDisk& a, const CellOnDisk& b) {
    return std::tie(a.cell.grid_index, a.cell.replicate) < std::tie(b.cell.grid_index, b.cell.replicate);
  });
  std::vector<CellResult> joined;
  const CellOnDisk* previous = nullptr;
  for (const CellOnDisk& c : cells) {
    if (previous && previous->cell.grid_index == c.cell.grid_index && previous->cell.replicate == c.cell.replicate) {
      if (reproducible_part(previous->cell) != reproducible_part(c.cell)) {
        throw std::invalid_argument(previous->path + " and " + c.path +
                                    " are two different results of one cell; keep the right one, delete the other "
                                    "(or both, to recompute it), then merge again");
      }
      continue;
    }
    joined.push_back(c.cell);
    previous = &c;
  }
  return joined;
}

}  // namespace stobench
