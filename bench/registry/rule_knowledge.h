#pragma once
// What each estimator's default tuning rule (estimators/tuning_rules.h) reads of a scenario's
// knowledge, {"rule": "default", KEY: value, ...}: the keys it needs and those it takes a default
// for. The scenario reader demands exactly the needed keys, `stobench list` and docs/scenario.md
// name them, and a test holds the lists to what the rules read.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "stobench/estimators/tuning_rules.h"

namespace stobench {

/// One key of a rule's knowledge: the ScenarioKnowledge field it sets, and what it is.
struct KnowledgeKey {
  std::string_view name;
  double ScenarioKnowledge::*field;
  bool zero_allowed;  ///< noise_std may be 0 (noise-free); every other key must be > 0
  std::string_view meaning;
};

/// Every key a default rule may read, in the order of the documentation.
std::span<const KnowledgeKey> knowledge_keys();

struct RuleKnowledge {
  std::vector<std::string_view> required;  ///< no default: a scenario must give them
  std::vector<std::string_view> optional;  ///< read when given, else ScenarioKnowledge's default
};

/// The knowledge the default rule of estimator `name` reads (std::invalid_argument for an unknown name).
RuleKnowledge rule_knowledge(std::string_view name);

/// "f_plus; optional: noise_std, condition5_q" — for messages and `stobench list`.
std::string describe_rule_knowledge(const RuleKnowledge& k);

}  // namespace stobench
