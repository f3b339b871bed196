// weights.json: the learned weights of the ten configuration criteria (thesis 7.3.1), written by
// `gripsim report` and read by `--weights FILE` and campaign files (selection: {weights: FILE}).
//
//   {
//     "format": "gripsim-weights 1",
//     "campaign": "reference",                       // the campaign it was learned from
//     "model": "P(clean) = 1 / (1 + exp(-(intercept - sum of weight * transform(criterion))))",
//     "clip_level": 0.9,                             // quantile level of every clip_at
//     "intercept": 5.77,
//     "criteria": {"c1": {"transform": "log1p_clip", "clip_at": 9.09, "weight": 0.08}, ... "s4": {...}},
//     "validation": {"nested_loso_auc": 0.894, "sum_auc": 0.843, ...}   // numbers or null
//   }
//
// Every one of c1-c6 and s1-s4 is required, nothing else is accepted; "model" is for the reader.
#pragma once

#include <string>

#include "gripsim/learned_weights.hpp"

namespace gripsim::io {

std::string weightsJson(const LearnedWeights& w);

// Throws InputError(path, "key 'criteria.c4.weight': must be a finite number") and the like:
// the key that is wrong, missing or unknown; a file that is not JSON is named with the byte.
LearnedWeights readWeightsFile(const std::string& path);
LearnedWeights parseWeights(const std::string& text, const std::string& source);

}  // namespace gripsim::io
