// A success rate with its Wilson score interval: the verdict of a grip over repeated trials
// (a grip near its limit holds with a probability, not always or never); and the agreement of
// two binary labellings of the same trials (two engines, two solver settings).
#pragma once

namespace gripsim {

struct Proportion {
  int successes = 0;
  int trials = 0;
  double p = 0;   // successes / trials (0 when there are none)
  double lo = 0;  // Wilson score interval at `z` (1.96: 95 %); [0, 1] when there are no trials
  double hi = 1;
};

// Wilson (1927): unlike the normal approximation it stays inside [0, 1] and is not empty at 0
// or n successes, which small ensembles of trials often have.
Proportion wilsonInterval(int successes, int trials, double z = 1.96);

// Cohen's kappa of two binary labellings of the same items from their 2 x 2 counts (both
// positive, only the first, only the second, neither): (p_o - p_e) / (1 - p_e), p_o the share
// labelled alike, p_e = p_a p_b + (1 - p_a)(1 - p_b) from each labelling's positive share. NaN
// without items, or when p_e is 1 (both label every item alike). The one definition: the
// report's engine agreement and the fidelity study's label agreement both use it.
double cohenKappa(long both, long first_only, long second_only, long neither);

}  // namespace gripsim
