include(GoogleTest)

# Shared test helpers (allocation counting, ...).
add_library(test_support STATIC support/allocation_counter.cc support/run_command.cc)
target_link_libraries(test_support PUBLIC stobench_options)

# The LaTeX of `report --format latex` is compiled where pdflatex is installed (Debian
# texlive-latex-base and texlive-latex-recommended, for booktabs); scripts/install_deps.sh does not
# install them (about 50 MB and over a minute), so elsewhere it is checked structurally only and
# the compile test reports itself skipped.
find_program(STOBENCH_PDFLATEX pdflatex)
if(NOT STOBENCH_PDFLATEX)
  set(STOBENCH_PDFLATEX "")
  message(STATUS "pdflatex not found: the LaTeX tables are checked structurally, not compiled")
endif()

# What every test binary compiles and links with; the definitions are the same for all, so they
# share one precompiled header (with GoogleTest's).
function(stobench_test_settings target)
  target_link_libraries(${target} PRIVATE bench_experiments bench_tuning bench_identification bench_timing_report
                        test_support GTest::gtest ${ARGN})
  target_compile_definitions(${target} PRIVATE
    STOBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STOBENCH_BINARY="$<TARGET_FILE:stobench>"
    STOBENCH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    STOBENCH_PDFLATEX="${STOBENCH_PDFLATEX}")
endfunction()

if(STOBENCH_PCH)
  add_library(stobench_test_pch OBJECT ${PROJECT_SOURCE_DIR}/cmake/pch.cc)
  stobench_test_settings(stobench_test_pch)
  target_precompile_headers(stobench_test_pch PRIVATE ${STOBENCH_PCH_HEADERS} <ceres/jet.h> <gtest/gtest.h>)
endif()

# stobench_add_test(NAME source.cc... [LIBS lib...]): one GoogleTest binary, its tests registered
# with ctest one by one.
function(stobench_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  stobench_test_settings(${name} GTest::gtest_main ${ARG_LIBS})
  stobench_use_pch(FROM stobench_test_pch ${name})
  # Many tests run the CLI (STOBENCH_BINARY), so it is built before they link. With Ninja that is
  # a dependency of the link only: add_dependencies would hold back the tests' compiles until the
  # CLI is linked, leaving a core idle while its last sources compile.
  if(CMAKE_GENERATOR MATCHES "Ninja")
    set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS $<TARGET_FILE:stobench>)
  else()
    add_dependencies(${name} stobench)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

stobench_add_test(gain_design_test estimators/gain_design_test.cc)
stobench_add_test(super_twisting_observer_test estimators/super_twisting_observer_test.cc)
stobench_add_test(truth_simulator_test plants/truth_simulator_test.cc estimators/portable_trig_test.cc)
stobench_add_test(error_metrics_test bench/metrics/error_metrics_test.cc bench/metrics/truth_reference_test.cc
                  bench/metrics/estimate_metrics_test.cc)
stobench_add_test(paper_example_test bench/experiments/paper_example_test.cc bench/experiments/study_traces_test.cc)
stobench_add_test(scenario_test bench/study/scenario_test.cc bench/study/rule_knowledge_test.cc
                  bench/study/input_catalogue_test.cc bench/study/categorical_sweep_test.cc
                  bench/study/scenario_validation_test.cc)
stobench_add_test(study_runner_test bench/study/study_runner_test.cc bench/study/merged_traces_test.cc
                  bench/study/replicate_batching_test.cc
                  bench/study/initial_estimate_test.cc
                  bench/study/disturbance_test.cc bench/study/window_metrics_test.cc
                  bench/study/estimator_params_test.cc bench/study/rule_noise_level_test.cc
                  bench/study/signal_plant_test.cc bench/study/model_parameters_test.cc)
stobench_add_test(super_twisting_step_test estimators/super_twisting_step_test.cc)
stobench_add_test(discretization_study_test bench/experiments/discretization_study_test.cc)
stobench_add_test(log_csv_test identification/log_csv_test.cc LIBS identification)
stobench_add_test(friction_identification_test identification/friction_identification_test.cc
                  identification/model_mismatch_test.cc identification/fit_progress_test.cc LIBS identification)
stobench_add_test(inverse_dynamics_test identification/zero_phase_filter_test.cc
                  identification/inverse_dynamics_fit_test.cc LIBS identification)
stobench_add_test(identify_commands_test bench/cli/identify_commands_test.cc bench/cli/identify_memory_test.cc
                  ${PROJECT_SOURCE_DIR}/bench/cli/identify_commands.cc
                  LIBS bench_identification CLI11::CLI11)
stobench_add_test(identification_source_test bench/identification/identification_source_test.cc LIBS bench_identification)
stobench_add_test(identification_logs_test bench/identification/identification_logs_test.cc LIBS bench_identification)
stobench_add_test(identification_workflow_test bench/identification/identification_workflow_test.cc)
stobench_add_test(log_estimation_test bench/identification/log_estimation_test.cc
                  bench/identification/closed_loop_replay_test.cc)
stobench_add_test(random_test plants/random_test.cc)
stobench_add_test(sensor_test plants/sensor_test.cc)
stobench_add_test(friction_test plants/friction_test.cc)
stobench_add_test(stick_slip_rig_test plants/stick_slip_rig_test.cc)
stobench_add_test(two_link_arm_test plants/two_link_arm_test.cc)
stobench_add_test(sampled_run_test plants/sampled_run_test.cc plants/cascaded_position_drive_test.cc)
stobench_add_test(autodiff_models_test plants/autodiff_models_test.cc LIBS Ceres::ceres)
stobench_add_test(single_joint_plants_test plants/single_joint_plants_test.cc LIBS Ceres::ceres)
stobench_add_test(estimator_contract_test bench/experiments/estimator_contract_test.cc)
stobench_add_test(luenberger_observer_test estimators/luenberger_observer_test.cc)
stobench_add_test(high_gain_observer_test estimators/high_gain_observer_test.cc)
stobench_add_test(kalman_filter_test estimators/kalman_filter_test.cc)
stobench_add_test(levant_differentiator_test estimators/levant_differentiator_test.cc)
stobench_add_test(extended_kalman_filter_test estimators/extended_kalman_filter_test.cc estimators/dual_number_test.cc)
stobench_add_test(registry_test bench/registry/estimator_set_test.cc bench/registry/estimator_params_test.cc
                  bench/registry/plant_registry_test.cc)
stobench_add_test(tuning_rules_test estimators/tuning_rules_test.cc)
stobench_add_test(gain_tuner_test bench/tuning/gain_tuner_test.cc)
stobench_add_test(command_line_test bench/cli/command_line_test.cc)
stobench_add_test(slurm_commands_test bench/cli/slurm_commands_test.cc)
stobench_add_test(progress_bar_test bench/io/progress_bar_test.cc)
stobench_add_test(bench_report_test bench/timing/bench_report_test.cc)
stobench_add_test(step_floors_test bench/timing/step_floors_test.cc ${PROJECT_SOURCE_DIR}/bench/timing/benchmark_inputs.cc)
stobench_add_test(ekf_floor_lanes_test bench/timing/ekf_floor_lanes_test.cc
                  ${PROJECT_SOURCE_DIR}/bench/timing/benchmark_inputs.cc)
stobench_add_test(published_tables_test bench/study/published_tables_test.cc)
stobench_add_test(run_faults_test bench/study/run_faults_test.cc)
stobench_add_test(table_formats_test bench/study/table_formats_test.cc)
stobench_add_test(json_document_test bench/io/json_document_test.cc)
stobench_add_test(hostile_use_test bench/study/hostile_use_test.cc)

# The rooms' include direction (docs/architecture.md), checked on every include of the tree.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME IncludeDirection.EveryIncludeFollowsTheRoomTable
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/architecture/include_direction_test.py ${PROJECT_SOURCE_DIR})

# The Python tests run Debian's python3 (python3-matplotlib, python3-scipy; scripts/install_deps.sh),
# as scripts/demo.sh does: a python3 earlier on PATH (pyenv, venv) may lack them.
set(STOBENCH_PYTHON /usr/bin/python3 CACHE FILEPATH "the python3 with Debian's matplotlib and SciPy")

# Every figure of bench/plots, rendered from results/ and checked from matplotlib's layout.
add_test(NAME Figures.EveryFigureIsLegible
         COMMAND ${STOBENCH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bench/plots/figure_layout_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(Figures.EveryFigureIsLegible PROPERTIES TIMEOUT 300)

# docs/scenario.schema.json against `stobench validate` on the bad-scenario corpus and the built-in scenarios
# (python3-jsonschema; scripts/install_deps.sh).
add_test(NAME Schemas.AgreeWithTheValidatorAndThePublishedFiles
         COMMAND ${STOBENCH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bench/study/schema_corpus_test.py ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:stobench>)

# The EMPS benchmark's files as logs (bench/datasets/emps.py) and its reference fit; reported as
# skipped when the benchmark's files are not on this machine.
add_test(NAME EmpsDataset.ChecksumsConversionAndTheLogReader
         COMMAND ${STOBENCH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bench/datasets/emps_test.py $<TARGET_FILE:stobench>)
set_tests_properties(EmpsDataset.ChecksumsConversionAndTheLogReader PROPERTIES SKIP_RETURN_CODE 77)
