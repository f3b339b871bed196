#include "gripsim/physics/trial_frontend.hpp"

#include <cmath>

#include "gripsim/format.hpp"
#include "gripsim/physics/trial_fields.hpp"

namespace gripsim::physics {
namespace {

// NaN is not JSON: a measure that does not exist (a finger that never touched) is null.
template <class Field>
nlohmann::json toJsonValue(const Field& f, const CellValue& v) {
  switch (f.type) {
    case FieldType::Integer: return std::get<long long>(v);
    case FieldType::Unsigned: return static_cast<std::uint64_t>(std::get<long long>(v));
    case FieldType::Boolean: return std::get<long long>(v) != 0;
    case FieldType::Text: return std::get<std::string>(v);
    case FieldType::Real: break;
  }
  const double x = std::get<double>(v);
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

// Every field of a record as JSON members of `j`; a finger group as one array of three.
template <class Fields, class Record>
void addFields(nlohmann::json& j, const Fields& fields, const Record& record) {
  for (const auto& f : fields) {
    nlohmann::json v = toJsonValue(f, f.get(record));
    if (f.group.empty()) j[f.name] = std::move(v);
    else j[f.group][static_cast<std::size_t>(f.finger)] = std::move(v);
  }
}

// Every physics setting, as the campaign file's `physics:` keys name them.
nlohmann::json physicsJson(const PhysicsSettings& p) {
  nlohmann::json settings;
  addFields(settings, physicsFields(), p);
  return settings;
}

}  // namespace

nlohmann::json trialJson(const std::string& shape, const RankedConfiguration& rc, const TrialConditions& c,
                         const PhysicsSettings& p, const TrialResult& r) {
  nlohmann::json j;
  j["shape"] = shape;
  j["config_id"] = rc.config.id;
  j["rank"] = rc.rank;
  j["quality"] = rc.quality;
  j["engine"] = engineName(p.engine);  // beside the key, as the campaign store's engine column
  addFields(j, resultFields(), r);
  addFields(j["conditions"], conditionColumns(), c);
  j["physics"] = physicsJson(p);
  return j;
}

nlohmann::json sampledJson(const std::string& shape, const RankedConfiguration& rc, const TrialConditions& c,
                           const PhysicsSettings& p, const SamplePerturbation& perturbation, const SampledVerdict& v) {
  nlohmann::json j;
  j["shape"] = shape;
  j["config_id"] = rc.config.id;
  j["rank"] = rc.rank;
  j["quality"] = rc.quality;
  j["engine"] = engineName(p.engine);
  j["samples"] = v.trials.size();
  j["perturbation"] = {{"palm_mm", perturbation.palm_mm},
                       {"yaw_deg", perturbation.yaw_deg},
                       {"mu_rel", perturbation.mu_rel},
                       {"mass_rel", perturbation.mass_rel}};
  for (const TrialOutcome o : {TrialOutcome::Clean, TrialOutcome::Held, TrialOutcome::Dropped, TrialOutcome::Unstable})
    j["outcomes"][outcomeName(o)] = v.outcomes[static_cast<std::size_t>(o)];
  auto rate = [&](const std::string& name, const Proportion& q) {
    j[name] = q.p;
    j[name + "_lo"] = q.lo;
    j[name + "_hi"] = q.hi;
  };
  rate("p_clean", v.clean);
  rate("p_held_or_clean", v.held_or_clean);
  addFields(j["conditions"], conditionColumns(), c);
  j["physics"] = physicsJson(p);
  nlohmann::json& trials = j["trials"];
  trials = nlohmann::json::array();
  for (const auto& t : v.trials) {
    nlohmann::json one;
    addFields(one, conditionColumns(), t.conditions);
    one["outcome"] = outcomeName(t.result.outcome);
    one["failure_reason"] = t.result.failure_reason;
    trials.push_back(std::move(one));
  }
  return j;
}

}  // namespace gripsim::physics
