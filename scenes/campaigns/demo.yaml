# Demo campaign, run from scratch by `make demo`: three built-in shapes of the reference
# campaign with its seed, selection, conditions, engines and physics, so that every demo trial
# is also a trial of the committed reference database (results/campaigns/reference.db). The
# demo checks that they agree (tools/compare_trials.py): the physics really runs, and it
# reproduces. 180 trials per engine: a minute or two on two cores.
name: demo
seed: 20261212
shapes: [duck, star, bridge]
configurations: {top: 5, sample: 5}
selection: {mu: 0.4, pos_error_mm: 2, weight: 1}   # the thesis's default parameters
conditions:
  mu: [0.3, 0.6, 1.2]
  weight: [0.5, 2]             # light, heavy (mass = base_mass_kg x weight)
  pos_error_mm: [2]            # spread of the palm's positioning error, drawn per trial
  repeats: 1
engines: [bullet, mujoco]
