#pragma once
// Where a result came from: every results file carries this block, so a number can be traced to
// the code, the compiler and the machine that produced it.

#include <nlohmann/json.hpp>
#include <string>

namespace stobench {

/// Version of the layout of stobench's result files; bumped on any incompatible change.
inline constexpr int kResultsSchemaVersion = 1;

const char* build_version();     ///< the project's version, project(VERSION) of CMakeLists.txt
const char* build_git_commit();  ///< generated at build time (cmake/write_git_commit.cmake)
const char* build_compiler();    ///< compiler id and version
const char* build_flags();       ///< the C++ flags of the build type used
const char* build_type();

/// {schema_version, generator, git_commit, compiler, flags, build_type, machine{...}}
nlohmann::json provenance_json();

/// Writes text to path atomically: a new temporary file in the same directory, created with
/// O_CREAT | O_EXCL | O_NOFOLLOW (never an existing file, never through a symlink) and named
/// "<path>.tmp.<pid>.<n>", then a rename, so a crash never leaves a half-written file. Creates
/// the parent directory. Throws std::runtime_error naming the path on failure (the temporary is
/// removed).
void write_file_atomically(const std::string& path, const std::string& text);

/// Removes the temporaries of write_file_atomically in dir whose writer process is dead (killed
/// while writing); returns how many.
long remove_stale_temporaries(const std::string& dir);

}  // namespace stobench
