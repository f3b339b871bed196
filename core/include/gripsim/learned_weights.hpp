// Learned weights of the ten configuration criteria (thesis 7.3.1): each criterion is bounded
// by a transform, weighted, and the sum turned into a probability of a clean grip. The model
// is fitted by the report (sim/report/learned_model) and read from weights.json by
// io/weights_file; here it is only evaluated and used to rank.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gripsim/criteria.hpp"
#include "gripsim/ranking.hpp"

namespace gripsim {

constexpr int kNumQualityCriteria = 10;  // C1-C6, S1-S4: the terms of the overall quality

// A bounded transform of one criterion x (lower is better, >= 0 by construction):
//   clip:       min(x, clip_at)
//   log1p_clip: log(1 + min(max(x, 0), clip_at))
// clip_at is a quantile of the criterion over the training trials (its level is recorded in
// LearnedWeights::clip_level). A non-finite x counts as clip_at: the worst bounded value.
enum class Transform { Clip, Log1pClip };
const char* transformName(Transform t);                        // "clip", "log1p_clip"
std::optional<Transform> transformFromName(const std::string& name);
double applyTransform(Transform t, double clip_at, double x);

struct CriterionWeight {
  Transform transform = Transform::Clip;
  double clip_at = 0;  // in the criterion's unit
  double weight = 0;   // per unit of the transformed value; >= 0 expected (lower is better)
};

struct LearnedWeights {
  std::string campaign;                                      // name of the campaign learned from
  double clip_level = 0;                                     // quantile level of every clip_at
  std::array<CriterionWeight, kNumQualityCriteria> criteria; // C1-C6, S1-S4
  double intercept = 0;
  std::vector<std::pair<std::string, double>> validation;    // named figures, e.g. loso_auc
};

// P(clean) = 1 / (1 + exp(-(intercept - sum_k weight_k * transform_k(x_k)))).
double learnedLogit(const LearnedWeights& w, const CriteriaValues& v);
double learnedProbability(const LearnedWeights& w, const CriteriaValues& v);

// Ranks the configurations by the learned probability, highest first (ties: lower quality,
// then lower id): sets every learned_score, rank and config_order. quality is untouched (it
// stays the thesis's sum); grasps keep their ranks, their config_ids follow the new order.
void rankByLearnedWeights(Ranking& r, const LearnedWeights& w);
// Whether rankByLearnedWeights ranked `r` (its configurations have a learned_score).
bool rankedByLearnedWeights(const Ranking& r);

}  // namespace gripsim
