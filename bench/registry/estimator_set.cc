#include "bench/registry/estimator_set.h"

#include <algorithm>
#include <array>

#include "bench/io/json_reader.h"
#include "stobench/estimators/parameter_checks.h"

namespace stobench {
namespace {

constexpr std::array<std::string_view, 8> kNames = {"super_twisting", "luenberger", "high_gain", "ekf",
                                                    "ekf_friction",   "kalman",     "kalman_ca", "levant"};

}  // namespace

std::span<const std::string_view> estimator_names() { return kNames; }

std::vector<std::string> parse_estimator_list(std::string_view comma_separated) {
  std::vector<std::string> names;
  if (comma_separated.empty() || comma_separated == "all") {
    for (std::string_view n : kNames) names.emplace_back(n);
    return names;
  }
  std::size_t start = 0;
  while (start <= comma_separated.size()) {
    const std::size_t end = std::min(comma_separated.find(',', start), comma_separated.size());
    const std::string name(comma_separated.substr(start, end - start));
    require(std::find(kNames.begin(), kNames.end(), name) != kNames.end(),
            "estimators: unknown estimator \"" + name + "\" in \"" + std::string(comma_separated) + "\"");
    require(std::find(names.begin(), names.end(), name) == names.end(),
            "estimators: \"" + name + "\" is listed twice in \"" + std::string(comma_separated) + "\"");
    names.push_back(name);
    start = end + 1;
  }
  return names;
}

void require_known_estimator(std::string_view name, const std::string& path) {
  std::vector<std::string> names(kNames.begin(), kNames.end());
  if (std::find(names.begin(), names.end(), name) != names.end()) return;
  std::string message = "unknown estimator \"" + std::string(name) + "\"";
  if (auto near = closest_match(std::string(name), names)) message += " (did you mean \"" + *near + "\"?)";
  std::string known;
  for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
  throw JsonInputError(path, message + "; known: " + known);
}

std::vector<std::pair<std::string, std::string>> estimator_catalogue() {
  return {
      {"super_twisting",
       "the paper's super-twisting observer, eq. (3)-(4); alpha, lambda, optional discretization "
       "(explicit_euler = form (9), semi_implicit, implicit) and injection_time_constant"},
      {"luenberger", "Luenberger observer on the nominal model, poles matched exactly in discrete time; omega_n, zeta"},
      {"high_gain", "Khalil's high-gain observer, bilinear discretization; a1, a2, epsilon"},
      {"ekf", "extended Kalman filter on the nominal model (Joseph form, autodiff Jacobian)"},
      {"ekf_friction", "EKF with the friction level as a random-walk state"},
      {"kalman", "model-free constant-velocity Kalman filter, steady-state gain from the Riccati equation"},
      {"kalman_ca", "model-free constant-acceleration Kalman filter"},
      {"levant", "Levant's robust exact differentiator (Remark 2); lipschitz_bound, optional discretization"}};
}

}  // namespace stobench
