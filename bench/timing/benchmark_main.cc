// stobench_benchmarks: Google Benchmark's command line, with the build's provenance added to the
// JSON context (--benchmark_out) so every timing can be traced to a commit, compiler and flags.

#include <benchmark/benchmark.h>

#include "bench/io/provenance.h"

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const nlohmann::json provenance = stobench::provenance_json();
  benchmark::AddCustomContext("stobench_git_commit", stobench::build_git_commit());
  benchmark::AddCustomContext("stobench_compiler", stobench::build_compiler());
  benchmark::AddCustomContext("stobench_flags", stobench::build_flags());
  benchmark::AddCustomContext("stobench_build_type", stobench::build_type());
  benchmark::AddCustomContext("cpu_model", provenance["machine"].value("cpu", "unknown"));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
