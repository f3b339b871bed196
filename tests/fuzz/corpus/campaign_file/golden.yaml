# The determinism golden campaign: a fixed small set of real physics trials whose
# exported CSV hash is tests/data/golden/golden.fnv1a64, for every --jobs. After a deliberate
# change of the physics or the ranking, regenerate the hash with
#   GRIPSIM_UPDATE_GOLDEN=1 <build>/tests/test_determinism_golden
# and say why in the commit message.
name: golden
seed: 808
shapes: [disk, square, triangle]
configurations: {top: 2, sample: 1}
selection: {mu: 0.4, pos_error_mm: 2, weight: 1}
conditions:
  mu: [0.3, 0.9]
  pos_error_mm: 1
  repeats: 1
physics:
  hold_s: 0.2
