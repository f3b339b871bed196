// Fitting learned weights of the ten configuration criteria (thesis 7.3.1):
// L2-regularised logistic regression of the clean label on bounded transforms of the criteria,
// the transform, its clipping quantile and the penalty chosen by leave-one-shape-out (LOSO)
// validation, and evaluated by nested LOSO: each shape is predicted by a model whose fit and
// whose choice never saw it.
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "gripsim/learned_weights.hpp"

namespace gripsim::report {

// One candidate of the validation grid.
struct ModelChoice {
  Transform transform = Transform::Log1pClip;
  double clip_level = 0.99;  // quantile of each criterion over the training trials
  double penalty = 1.0;      // ridge on the standardised weights (fitLogistic)
};

struct LearnedModelOptions {
  std::vector<Transform> transforms{Transform::Clip, Transform::Log1pClip};
  std::vector<double> clip_levels{0.9, 0.99};
  std::vector<double> penalties{0.1, 1, 10, 100, 1000, 10000};
  // Weights constrained to >= 0 (every criterion is lower-is-better): a criterion whose
  // unconstrained weight comes out negative is left out and the rest refitted.
  bool nonneg = false;
  // Used without validation when there are fewer than three shapes.
  ModelChoice fallback;
};

struct LearnedFit {
  LearnedWeights weights;      // fitted on every row with `choice`; campaign and validation left to the caller
  ModelChoice choice;          // chosen by LOSO over every shape
  bool validated = false;      // false: fewer than three shapes, `fallback` used, no LOSO figures
  double choice_loso_auc = 0;  // LOSO AUC of `choice` (the figure it was chosen by; optimistic)
  std::vector<double> nested_p;         // per row: nested LOSO probability (NaN when !validated)
  std::vector<ModelChoice> outer_choices;  // per shape: the choice its nested prediction used
  std::array<double, kNumQualityCriteria> feature_sd{};  // sd of each transformed criterion, all rows
};

// x: one row per trial, the ten raw criteria (C1-C6, S1-S4); y: 1 clean; shape: 0..n_shapes-1.
LearnedFit fitLearnedWeights(const Eigen::MatrixXd& x, const std::vector<int>& y, const std::vector<int>& shape,
                             int n_shapes, const LearnedModelOptions& opt = {});

// The model of `choice` fitted on the rows `rows` (clip quantiles from those rows only).
LearnedWeights fitChoice(const Eigen::MatrixXd& x, const std::vector<int>& y, const std::vector<int>& rows,
                         const ModelChoice& choice, bool nonneg);

}  // namespace gripsim::report
