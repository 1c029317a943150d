#pragma once
// JSON for the library's value types: fixed-size vectors to and from arrays, the sign function
// and the check of condition (5). The models' describe() and the bench's tables use them; the
// observers in estimators/ know no JSON, so a controller that links them needs only Eigen.

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "stobench/estimators/gain_design.h"
#include "stobench/estimators/parameter_checks.h"
#include "stobench/estimators/sign.h"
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

inline nlohmann::json to_json(const SignFunction& sign) {
  const char* names[] = {"exact", "tanh", "rational"};
  nlohmann::json j = {{"kind", names[static_cast<int>(sign.kind)]}};
  if (sign.kind != SignFunction::Kind::kExact) j["width"] = sign.width;
  return j;
}

inline nlohmann::json to_json(const GainCheck& check) {
  nlohmann::json j = {
      {"satisfied", check.satisfied}, {"alpha_exceeds_f_plus", check.alpha_exceeds_f_plus}, {"margin", check.margin}};
  // JSON has no infinity: an unbounded lambda_min is written as null, with the reason.
  if (std::isfinite(check.lambda_min)) {
    j["lambda_min"] = check.lambda_min;
  } else {
    j["lambda_min"] = nullptr;
    j["lambda_min_note"] = "no lambda satisfies (5) because alpha <= f_plus";
  }
  return j;
}

}  // namespace stobench
