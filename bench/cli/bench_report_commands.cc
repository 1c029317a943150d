// stobench bench-report: a stobench_benchmarks JSON file rendered as Markdown (bench/timing/bench_report.h).

#include <cstdio>
#include <memory>
#include <string>

#include "bench/cli/commands.h"
#include "bench/io/json_document.h"
#include "bench/io/provenance.h"
#include "bench/timing/bench_report.h"

namespace stobench {

void add_bench_report_commands(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("bench-report",
                         "render a stobench_benchmarks --benchmark_out JSON file as a Markdown table of ns per step "
                         "and the ratio to each row's floor");
  auto file = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("file", *file, "the JSON file written by stobench_benchmarks --benchmark_out")->required();
  cmd->add_option("--out", *out, "also write the Markdown to this file");
  cmd->callback([file, out] {
    const std::string markdown = render_benchmark_report(read_json_file(*file), *file);
    std::fputs(markdown.c_str(), stdout);
    if (!out->empty()) write_file_atomically(*out, markdown);
  });
}

}  // namespace stobench
