#pragma once
// Fixed-size Eigen vectors to and from JSON arrays, for params() and scenario files.

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "stobench/estimators/parameter_checks.h"
#include "stobench/estimators/types.h"

namespace stobench {

template <int N>
nlohmann::json to_json_array(const Vec<N>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int j = 0; j < N; ++j) a.push_back(v[j]);
  return a;
}

/// A number (the same for every coordinate) or an array of N numbers. Throws
/// std::invalid_argument naming path when j is neither.
template <int N>
Vec<N> vec_from_json(const nlohmann::json& j, std::string_view path) {
  Vec<N> v;
  if (j.is_number()) {
    v.setConstant(j.get<double>());
    return v;
  }
  require(j.is_array() && j.size() == static_cast<std::size_t>(N),
          std::string(path) + " must be a number or an array of " + std::to_string(N) + " numbers, got " + j.dump());
  for (int k = 0; k < N; ++k) {
    require(j[k].is_number(), std::string(path) + "[" + std::to_string(k) + "] must be a number, got " + j[k].dump());
    v[k] = j[k].get<double>();
  }
  return v;
}

}  // namespace stobench
