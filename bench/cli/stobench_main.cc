// The stobench command line: each subcommand group registers itself (bench/cli/commands.h).
// Exit codes: 0 success, 1 a run failed, 2 bad command line or parameters, 130 (SIGINT) or 143
// (SIGTERM) interrupted (finished work kept; rerun to resume).

#include <CLI/CLI.hpp>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/cli/commands.h"
#include "bench/io/provenance.h"

namespace {

/// The subcommand that ran, for the message of a failed run: "merge" in "stobench: merge failed: ...".
std::string command_name(const CLI::App& app) {
  const std::vector<CLI::App*> parsed = app.get_subcommands();
  return parsed.empty() ? std::string("command") : parsed.front()->get_name();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"stobench: velocity observers for mechanical systems with friction"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("stobench ") + stobench::build_version() + " (commit " +
                                        stobench::build_git_commit() + ", " + stobench::build_type() + ", " +
                                        stobench::build_compiler() + ")");
  stobench::add_paper_commands(app);
  stobench::add_run_commands(app);
  stobench::add_validate_commands(app);
  stobench::add_discretization_commands(app);
  stobench::add_identify_commands(app);
  stobench::add_estimate_commands(app);
  stobench::add_replay_commands(app);
  stobench::add_plant_commands(app);
  stobench::add_tune_commands(app);
  stobench::add_bench_report_commands(app);
  stobench::add_slurm_commands(app);
  if (argc > 1 && argv[1][0] != '-') {
    try {
      app.get_subcommand(argv[1]);
    } catch (const CLI::OptionNotFound&) {
      std::string known;
      for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
        known += (known.empty() ? "" : ", ") + sub->get_name();
      }
      std::cerr << "stobench: error: unknown command \"" << argv[1] << "\"; the commands are: " << known
                << " (stobench --help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const stobench::Interrupted& e) {
    std::cerr << "stobench: " << e.what() << "\n";
    return e.exit_code;
  } catch (const std::invalid_argument& e) {
    std::cerr << "stobench: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "stobench: " << command_name(app) << " failed: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
