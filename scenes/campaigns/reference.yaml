# Reference campaign, run by `make demo`: every built-in shape, its five best configurations
# and one from each of five strata of the rest of its rank (so that bad grips are tried
# too), under four friction coefficients, three weights and two positioning errors.
# About 2300 trials: a few minutes on two cores.
name: reference
seed: 20261212
shapes: [{builtin: all}]
configurations: {top: 5, sample: 5}
selection: {mu: 0.4, pos_error_mm: 2, weight: 1}   # the thesis's default parameters
conditions:
  mu: [0.3, 0.5, 0.8, 1.2]
  weight: [0.5, 1, 2]          # light, medium, heavy (mass = base_mass_kg x weight)
  pos_error_mm: [0, 2]         # spread of the palm's positioning error, drawn per trial
  repeats: 1
physics:
  hold_s: 0.5
