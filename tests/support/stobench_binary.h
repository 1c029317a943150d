#pragma once
// The stobench command line the tests run: STOBENCH_BINARY, which tests/CMakeLists.txt defines
// for every test binary.

#include <string>

namespace stobench::testing {

inline const std::string kStobenchBinary = STOBENCH_BINARY;

}  // namespace stobench::testing
