#pragma once
// The tuning rules of estimators/tuning_rules.h, by estimator name, in the JSON form a scenario's
// "params" takes and make_estimator reads (estimator_set.h).

#include <nlohmann/json.hpp>
#include <string_view>

#include "stobench/estimators/tuning_rules.h"

namespace stobench {

/// The parameters the rule gives estimator `name`. Throws std::invalid_argument for an unknown
/// name or knowledge the rule cannot use.
nlohmann::json tuned_params(std::string_view name, const ScenarioKnowledge& k);

nlohmann::json to_json(const ScenarioKnowledge& k);

}  // namespace stobench
