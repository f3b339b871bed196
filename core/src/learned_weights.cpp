// Learned weights of the ten configuration criteria: evaluation and ranking.
#include "gripsim/learned_weights.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace gripsim {

const char* transformName(Transform t) { return t == Transform::Clip ? "clip" : "log1p_clip"; }

std::optional<Transform> transformFromName(const std::string& name) {
  if (name == "clip") return Transform::Clip;
  if (name == "log1p_clip") return Transform::Log1pClip;
  return std::nullopt;
}

double applyTransform(Transform t, double clip_at, double x) {
  const double c = std::isfinite(x) ? std::min(x, clip_at) : clip_at;
  return t == Transform::Clip ? c : std::log1p(std::max(c, 0.0));
}

double learnedLogit(const LearnedWeights& w, const CriteriaValues& v) {
  double eta = w.intercept;
  for (int k = 0; k < kNumQualityCriteria; ++k) {
    const CriterionWeight& c = w.criteria[static_cast<std::size_t>(k)];
    eta -= c.weight * applyTransform(c.transform, c.clip_at, v[static_cast<std::size_t>(k)]);
  }
  return eta;
}

double learnedProbability(const LearnedWeights& w, const CriteriaValues& v) {
  return 1.0 / (1.0 + std::exp(-learnedLogit(w, v)));
}

void rankByLearnedWeights(Ranking& r, const LearnedWeights& w) {
  // Ordered by the logit, not the probability: far from the base rate probabilities round to 0 or 1.
  std::vector<double> logit(r.configs.size());
  for (std::size_t i = 0; i < r.configs.size(); ++i) {
    logit[i] = learnedLogit(w, r.configs[i].criteria);
    r.configs[i].learned_score = 1.0 / (1.0 + std::exp(-logit[i]));
  }
  r.config_order.resize(r.configs.size());
  std::iota(r.config_order.begin(), r.config_order.end(), 0);
  std::sort(r.config_order.begin(), r.config_order.end(), [&](int a, int b) {
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    if (logit[ua] != logit[ub]) return logit[ua] > logit[ub];
    if (r.configs[ua].quality != r.configs[ub].quality) return r.configs[ua].quality < r.configs[ub].quality;
    return a < b;
  });
  for (std::size_t k = 0; k < r.config_order.size(); ++k)
    r.configs[static_cast<std::size_t>(r.config_order[k])].rank = static_cast<int>(k) + 1;
  for (auto& g : r.grasps) g.config_ids.clear();
  for (int id : r.config_order)
    r.grasps[static_cast<std::size_t>(r.configs[static_cast<std::size_t>(id)].config.grasp_id)].config_ids.push_back(id);
}

bool rankedByLearnedWeights(const Ranking& r) {
  return !r.configs.empty() && std::isfinite(r.configs.front().learned_score);
}

}  // namespace gripsim
