# libFuzzer targets for every input stobench reads; scripts/test.sh runs each for a bounded time.
function(stobench_add_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE bench_study ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  stobench_use_pch(FROM stobench_pch ${name})
endfunction()

stobench_add_fuzzer(scenario_fuzzer scenario_fuzzer.cc)
stobench_add_fuzzer(table_fuzzer table_fuzzer.cc)
stobench_add_fuzzer(log_csv_fuzzer log_csv_fuzzer.cc logs)
stobench_add_fuzzer(cell_fuzzer cell_fuzzer.cc)
