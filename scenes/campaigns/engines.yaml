# The two-engine campaign (`make engines`): every trial run once in Bullet and once
# in MuJoCo, from the same hand description and object pieces, with the same conditions and
# seed. Every built-in shape, its three best configurations and one from each of three strata
# of the rest of its rank, at three frictions and two weights with a 2 mm positioning error.
# The report's "Two engines" section compares the engines trial by trial.
name: engines
seed: 20261216
shapes: [{builtin: all}]
configurations: {top: 3, sample: 3}
selection: {mu: 0.4, pos_error_mm: 2, weight: 1}   # the thesis's default parameters
conditions:
  mu: [0.3, 0.8, 1.5]
  weight: [1, 3]
  pos_error_mm: [2]
  repeats: 1
engines: [bullet, mujoco]
