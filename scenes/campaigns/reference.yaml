# Reference campaign, run by `make reference`: every built-in shape and the 32 MPEG-7
# silhouettes of tests/data/mpeg7 (real outlines nobody here drew, scaled to 110 mm across),
# their five best configurations and one from each of five strata of the rest of their rank
# (so that bad grips are tried too), under three friction coefficients and two weights with a
# 2 mm palm positioning error, on both engines. Five silhouettes have no feasible configuration
# at that size (brick-1, brick-2, guitar-1, watch-1, watch-2: no trials), several only a few:
# 2124 trials per engine, 4248 in all: 9 minutes on two quiet cores (8.0 trials/s; `make
# reference` 11.4 min with its report; the previous single-engine reference, 2688 Bullet
# trials, took about 15).
name: reference
seed: 20261212
shapes:
  - {builtin: all}
  - {file: ../../tests/data/mpeg7/*.png, size_mm: 110}
configurations: {top: 5, sample: 5}
selection: {mu: 0.4, pos_error_mm: 2, weight: 1}   # the thesis's default parameters
conditions:
  mu: [0.3, 0.6, 1.2]
  weight: [0.5, 2]             # light, heavy (mass = base_mass_kg x weight)
  pos_error_mm: [2]            # spread of the palm's positioning error, drawn per trial
  repeats: 1
engines: [bullet, mujoco]
