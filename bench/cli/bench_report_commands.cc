// stobench bench-report: scripts/bench.sh's measurements rendered as Markdown (bench/timing/bench_report.h).

#include <cstdio>
#include <memory>
#include <string>

#include "bench/cli/commands.h"
#include "bench/io/json_document.h"
#include "bench/io/provenance.h"
#include "bench/timing/bench_report.h"

namespace stobench {

namespace {

struct BenchReportCommand {
  std::string benchmarks, study, long_log, out;
  bool complete = false;
};

void run_bench_report(const BenchReportCommand& c) {
  BenchReportInputs inputs;
  inputs.benchmarks = read_json_file(c.benchmarks);
  inputs.benchmarks_path = c.benchmarks;
  if (!c.study.empty()) inputs.study = read_json_file(c.study);
  inputs.study_path = c.study;
  if (!c.long_log.empty()) inputs.long_log = read_json_file(c.long_log);
  inputs.long_log_path = c.long_log;
  const std::string markdown = render_benchmark_report(inputs, c.complete);
  std::fputs(markdown.c_str(), stdout);
  if (!c.out.empty()) write_file_atomically(c.out, markdown);
}

}  // namespace

void add_bench_report_commands(CLI::App& app) {
  auto* cmd = app.add_subcommand("bench-report",
                                 "render a stobench_benchmarks --benchmark_out JSON file (every repetition kept) as a "
                                 "Markdown table of ns per step, the ratio to each row's floor and the targets");
  auto c = std::make_shared<BenchReportCommand>();
  cmd->add_option("file", c->benchmarks, "the JSON file written by stobench_benchmarks --benchmark_out")->required();
  cmd->add_option("--study", c->study, "the timed study of scripts/bench.sh (monte_carlo_throughput.json)");
  cmd->add_option("--long-log", c->long_log,
                  "the long-log identification of scripts/bench.sh (long_log_identification.json)");
  cmd->add_flag("--complete", c->complete,
                "fail when a target is not measured (a benchmark or a file missing), as scripts/bench.sh does");
  cmd->add_option("--out", c->out, "also write the Markdown to this file");
  cmd->callback([c] { run_bench_report(*c); });
}

}  // namespace stobench
