#include "bench/registry/rule_knowledge.h"

#include <array>
#include <stdexcept>

namespace stobench {

std::span<const KnowledgeKey> knowledge_keys() {
  static constexpr std::array<KnowledgeKey, 6> kKeys = {{
      {"f_plus", &ScenarioKnowledge::f_plus, false, "bound on what the nominal model leaves out [position/s^2]"},
      {"acceleration_bound", &ScenarioKnowledge::acceleration_bound, false, "bound on |q''| [position/s^2]"},
      {"noise_std", &ScenarioKnowledge::noise_std, true,
       "sigma of the position noise (default: from \"measurement\", quantization included)"},
      {"initial_position_spread", &ScenarioKnowledge::initial_position_spread, false,
       "std of the initial position error (default 1)"},
      {"initial_velocity_spread", &ScenarioKnowledge::initial_velocity_spread, false,
       "std of the initial velocity error (default 1)"},
      {"condition5_q", &ScenarioKnowledge::condition5_q, false, "q of condition (5), in (0, 1) (default 0.1)"},
  }};
  return kKeys;
}

RuleKnowledge rule_knowledge(std::string_view name) {
  if (name == "super_twisting") return {{"f_plus"}, {"condition5_q"}};
  if (name == "luenberger" || name == "high_gain") return {{"f_plus"}, {"noise_std"}};
  if (name == "ekf" || name == "ekf_friction") {
    return {{"f_plus"}, {"noise_std", "initial_position_spread", "initial_velocity_spread"}};
  }
  if (name == "kalman" || name == "kalman_ca") return {{"acceleration_bound"}, {"noise_std"}};
  if (name == "levant") return {{"acceleration_bound"}, {}};
  throw std::invalid_argument("rule_knowledge: unknown estimator \"" + std::string(name) + "\"");
}

std::string describe_rule_knowledge(const RuleKnowledge& k) {
  const auto joined = [](const std::vector<std::string_view>& keys) {
    std::string out;
    for (std::string_view key : keys) out.append(out.empty() ? "" : ", ").append(key);
    return out;
  };
  std::string text = joined(k.required);
  if (!k.optional.empty()) text += "; optional: " + joined(k.optional);
  return text;
}

}  // namespace stobench
