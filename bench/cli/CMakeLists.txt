# The stobench command line: one file of subcommands per concern.
add_executable(stobench stobench_main.cc bench_report_commands.cc discretization_commands.cc estimate_commands.cc
               identify_commands.cc
               paper_commands.cc plant_commands.cc replay_commands.cc run_commands.cc scenario_inputs.cc slurm_commands.cc tune_commands.cc
               validate_commands.cc)
target_link_libraries(stobench PRIVATE bench_experiments bench_tuning bench_identification bench_timing_report
                      CLI11::CLI11)
# build/bench/stobench, the path the README and scripts use.
set_target_properties(stobench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
# Its own precompiled header, with CLI11's: every subcommand file includes CLI11 (commands.h), and
# parsing it once saves each about a quarter of its compile (slurm_commands.cc under the sanitizers:
# 26.8 s of CPU with the shared header, 19.4 s with this one).
if(TARGET stobench_pch)
  target_precompile_headers(stobench PRIVATE ${STOBENCH_PCH_HEADERS} <ceres/jet.h> <CLI/CLI.hpp>)
endif()
