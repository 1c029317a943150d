# The study engine: scenarios, cells, the runner, result tables.
add_library(bench_study case_spec.cc cell_files.cc cell_runner.cc merged_traces.cc result_table.cc scenario.cc study_limits.cc
                        study_runner.cc table_columns.cc table_csv.cc table_latex.cc table_report.cc)
target_link_libraries(bench_study PUBLIC bench_registry bench_metrics bench_io Threads::Threads)
stobench_use_pch(FROM stobench_pch bench_study)
