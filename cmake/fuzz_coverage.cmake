# The fuzzers' coverage instrumentation goes into the sources tests/fuzz/coverage_allowlist.txt
# names, matched by clang against each translation unit's file name. A unity build would compile
# those sources inside a target's unity_N_cxx.cxx, which the list cannot name, and the fuzzers
# would run with no coverage at all ("no interesting inputs were found"). So, in a fuzzing build,
# every source the list names stays a translation unit of its own; the rest stay in the unity build.

# The list's src: patterns as regular expressions over absolute paths.
function(stobench_fuzz_allowlist_regexes allowlist out_var)
  file(STRINGS "${allowlist}" lines REGEX "^src:")
  set(regexes)
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^src:" "" glob "${line}")
    string(REPLACE "." "\\." regex "${glob}")
    string(REPLACE "*" ".*" regex "${regex}")
    list(APPEND regexes "^${regex}$")
  endforeach()
  set(${out_var} "${regexes}" PARENT_SCOPE)
endfunction()

# Every target defined in dir and below.
function(stobench_targets_below dir out_var)
  get_property(targets DIRECTORY "${dir}" PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY "${dir}" PROPERTY SUBDIRECTORIES)
  foreach(subdir IN LISTS subdirs)
    stobench_targets_below("${subdir}" below)
    list(APPEND targets ${below})
  endforeach()
  set(${out_var} "${targets}" PARENT_SCOPE)
endfunction()

function(stobench_keep_fuzzed_sources_out_of_unity allowlist)
  stobench_fuzz_allowlist_regexes("${allowlist}" regexes)
  stobench_targets_below("${PROJECT_SOURCE_DIR}" targets)
  foreach(target IN LISTS targets)
    get_target_property(sources ${target} SOURCES)
    get_target_property(source_dir ${target} SOURCE_DIR)
    if(NOT sources)
      continue()
    endif()
    foreach(source IN LISTS sources)
      cmake_path(ABSOLUTE_PATH source BASE_DIRECTORY "${source_dir}" OUTPUT_VARIABLE path)
      foreach(regex IN LISTS regexes)
        if(path MATCHES "${regex}")
          set_source_files_properties("${path}" DIRECTORY "${source_dir}"
                                      PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
          break()
        endif()
      endforeach()
    endforeach()
  endforeach()
endfunction()
