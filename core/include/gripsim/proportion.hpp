// A success rate with its Wilson score interval: the verdict of a grip over repeated trials
// (a grip near its limit holds with a probability, not always or never).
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

}  // namespace gripsim
