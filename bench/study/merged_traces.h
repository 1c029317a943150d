#pragma once
// The traces of a sharded study, gathered beside its merged table: each shard keeps the traces of
// the cells it ran (SHARD/traces/g<G>_r<R>.csv and its .json); merge copies them into one traces/
// folder, so a study traced on a cluster reads like one traced on a single machine.

#include <string>
#include <vector>

#include "bench/study/scenario.h"

namespace stobench {

/// Copies every finished trace of the study directories (a CSV with its JSON beside it) into
/// traces_dir and returns how many cells' traces it holds. Refused, naming the files and the fix:
/// a trace of another version of the scenario (its fingerprint differs), and two different traces
/// of one cell. A CSV without its JSON is a trace whose cell did not finish, and is left out.
int gather_traces(const std::vector<std::string>& study_dirs, const Scenario& scenario, const std::string& traces_dir);

}  // namespace stobench
