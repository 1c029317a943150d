// stobench slurm: a study submitted to Slurm as a job array, one shard per task, and a merge job
// that runs when every task has succeeded.
//
// Slurm runs a copy of a batch script from its spool directory, so nothing in the scripts may be
// found relative to them: they name the binary, the scenario and the output by absolute paths.
// Layout under OUT (absolute):
//   slurm/NAME.array.sh, slurm/NAME.merge.sh   the batch scripts, as submitted
//   slurm/NAME-<array>_<task>.log, slurm/NAME-merge-<job>.log   the jobs' output
//   shards/<task>/NAME/   the shard of each task (resumable: finished cells are kept)
//   NAME/table.json, NAME/table.md   the merged study, NAME/traces/ the traced cells (--traces)

#include <sys/wait.h>

#include <array>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/cli/commands.h"
#include "bench/cli/scenario_inputs.h"
#include "bench/io/provenance.h"
#include "bench/io/shell_quote.h"
#include "bench/study/scenario.h"

namespace stobench {
namespace {

namespace fs = std::filesystem;

struct SlurmOptions {
  std::string scenario;
  int shards = 0;
  std::string out;
  std::string tasks;                        ///< the array indices to submit; empty: every shard
  std::vector<std::string> sbatch_options;  ///< after "--", given to both sbatch calls
  ScenarioInputs inputs;                    ///< given to every shard's run
};

/// The absolute paths a batch script names.
struct StudyPaths {
  std::string binary;    ///< this stobench
  std::string scenario;  ///< the scenario file
  fs::path out;          ///< OUT
  std::string name;      ///< the study's name
  fs::path slurm_dir() const { return out / "slurm"; }
  fs::path merged_table() const { return out / name / "table.json"; }
};

/// inputs: the scenario's inputs as arguments of run (run_arguments).
std::string array_script(const StudyPaths& p, int shards, const std::string& inputs) {
  return "#!/bin/bash\n"
         "# Written by stobench slurm: task i of the array runs shard i/" +
         std::to_string(shards) + " of study " + p.name +
         "; a rerun resumes from its finished cells.\n"
         "set -euo pipefail\n"
         "shard=\"${SLURM_ARRAY_TASK_ID:?submit this script with sbatch --array}\"\n"
         "exec " +
         shell_quote(p.binary) + " run " + shell_quote(p.scenario) + inputs + " --shard \"$shard/" +
         std::to_string(shards) + "\" --out " + shell_quote((p.out / "shards").string()) +
         "/\"$shard\" --threads \"${SLURM_CPUS_PER_TASK:-1}\"\n";
}

std::string merge_script(const StudyPaths& p) {
  return "#!/bin/bash\n"
         "# Written by stobench slurm: joins the shards of study " +
         p.name +
         " into its table once every task has succeeded.\n"
         "set -euo pipefail\n"
         "exec " +
         shell_quote(p.binary) + " merge " + shell_quote((p.out / "shards").string()) + "/*/" + shell_quote(p.name) +
         " --out " + shell_quote(p.merged_table().string()) + "\n";
}

/// Checks that --tasks, in sbatch's --array syntax (1,4-5; 0-7:2 every second; %2 at most two at
/// once), names only tasks of the study's shards.
void check_tasks(const std::string& spec, int shards) {
  const std::string fix = "; give tasks 0 to " + std::to_string(shards - 1) + " as sbatch --array does, e.g. 1,4-5";
  const std::regex item(R"((\d{1,9})(?:-(\d{1,9})(?::\d{1,9})?)?)");
  const std::size_t percent = spec.find('%');
  if (percent != std::string::npos && !std::regex_match(spec.substr(percent + 1), std::regex(R"(\d{1,9})"))) {
    throw std::invalid_argument("--tasks " + spec + ": expected %K, a number of tasks at once, at the end" + fix);
  }
  if (percent == 0 || spec.empty()) throw std::invalid_argument("--tasks " + spec + ": names no task" + fix);
  std::stringstream items(spec.substr(0, percent));
  for (std::string text; std::getline(items, text, ',');) {
    std::smatch m;
    if (!std::regex_match(text, m, item))
      throw std::invalid_argument("--tasks " + spec + ": bad item \"" + text + "\"" + fix);
    const long first = std::stol(m[1]);
    const long last = m[2].matched ? std::stol(m[2]) : first;
    if (first > last || last >= shards) {
      throw std::invalid_argument("--tasks " + spec + ": \"" + text + "\" is not a range of the " +
                                  std::to_string(shards) + " tasks" + fix);
    }
  }
}

/// Runs sbatch --parsable with these arguments and returns the job id it prints; sbatch's own
/// messages go to standard error as they are.
std::string sbatch(const std::vector<std::string>& arguments) {
  std::string command = "sbatch --parsable";
  for (const std::string& a : arguments) command += " " + shell_quote(a);
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot run sbatch");
  std::string output;
  std::array<char, 256> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  if (code == 127) throw std::runtime_error("sbatch not found: run stobench slurm where Slurm's commands are");
  if (code != 0) throw std::runtime_error("sbatch failed (exit code " + std::to_string(code) + "), see above");
  std::size_t digits = 0;
  while (digits < output.size() && std::isdigit(static_cast<unsigned char>(output[digits]))) ++digits;
  if (digits == 0) throw std::runtime_error("sbatch printed no job id: \"" + output + "\"");
  return output.substr(0, digits);
}

void submit(const SlurmOptions& o) {
  // The scenario with its inputs in place, as each shard will read it: a bad input is refused here,
  // before anything is submitted.
  const Scenario scenario = load_scenario(o.scenario, o.inputs);
  const long cells = static_cast<long>(scenario.grid.size()) * scenario.seed_count;
  if (o.shards > cells) {
    throw std::invalid_argument("--shards " + std::to_string(o.shards) + ": study " + scenario.name + " has " +
                                std::to_string(cells) + " cells; use at most " + std::to_string(cells) + " shards");
  }
  const StudyPaths paths{fs::canonical("/proc/self/exe").string(), fs::canonical(o.scenario).string(),
                         fs::absolute(o.out).lexically_normal(), scenario.name};
  const std::string array_path = (paths.slurm_dir() / (paths.name + ".array.sh")).string();
  const std::string merge_path = (paths.slurm_dir() / (paths.name + ".merge.sh")).string();
  write_file_atomically(array_path, array_script(paths, o.shards, run_arguments(o.inputs)));
  write_file_atomically(merge_path, merge_script(paths));

  const std::string tasks = o.tasks.empty() ? "0-" + std::to_string(o.shards - 1) : o.tasks;
  check_tasks(tasks, o.shards);
  std::vector<std::string> array_arguments = {"--array=" + tasks, "--job-name=stobench-" + paths.name,
                                              "--output=" + (paths.slurm_dir() / (paths.name + "-%A_%a.log")).string()};
  array_arguments.insert(array_arguments.end(), o.sbatch_options.begin(), o.sbatch_options.end());
  array_arguments.push_back(array_path);
  const std::string array_job = sbatch(array_arguments);

  // --kill-on-invalid-dep: if a task fails, Slurm cancels the merge instead of keeping it pending.
  std::vector<std::string> merge_arguments = {
      "--dependency=afterok:" + array_job, "--kill-on-invalid-dep=yes", "--job-name=stobench-" + paths.name + "-merge",
      "--output=" + (paths.slurm_dir() / (paths.name + "-merge-%j.log")).string()};
  merge_arguments.insert(merge_arguments.end(), o.sbatch_options.begin(), o.sbatch_options.end());
  merge_arguments.push_back(merge_path);
  const std::string merge_job = sbatch(merge_arguments);

  std::printf("%s: submitted job array %s (tasks %s of %d shards) and merge job %s after it\n", paths.name.c_str(),
              array_job.c_str(), tasks.c_str(), o.shards, merge_job.c_str());
  std::printf("  logs in %s; the table will be %s (and table.md beside it)\n", paths.slurm_dir().c_str(),
              paths.merged_table().c_str());
  std::printf("  if a task fails, run the same command again: finished cells are kept, only the rest runs\n");
}

}  // namespace

void add_slurm_commands(CLI::App& app) {
  auto o = std::make_shared<SlurmOptions>();
  CLI::App* slurm = app.add_subcommand(
      "slurm", "submit a study to Slurm: a job array of --shards tasks, then a job that merges them");
  slurm->add_option("scenario", o->scenario, "the scenario JSON file")->required()->check(CLI::ExistingFile);
  slurm->add_option("--shards", o->shards, "the number of array tasks, each a shard of the study")
      ->required()
      ->check(CLI::Range(1, 1000000));
  slurm->add_option("--out", o->out, "output directory on storage every node sees")->required();
  slurm->add_option("--tasks", o->tasks, "submit only these array tasks, e.g. 1,4-5 (default: all)");
  add_scenario_input_options(*slurm, o->inputs);
  slurm->add_option("sbatch_options", o->sbatch_options, "after --: options for sbatch, e.g. -- --time=1:00:00");
  slurm->callback([o] { submit(*o); });
}

}  // namespace stobench
