# Closing the loop, step 3 of `make loop`: the seven held-out shapes (the ones
# loop_learn.yaml does not have), their three best configurations by the plain sum, under the
# conditions of the learning campaign. The same file as loop_test_learned.yaml but for the
# ranking; the same seed, so a configuration both pick gets the same trials. 126 trials.
name: loop-test-sum
seed: 20261216
shapes: [bridge, disk, ghost, nut, shazia, square, triangle]
configurations: {top: 3, sample: 0}
selection: {mu: 0.4, pos_error_mm: 2, weight: 1}
conditions:
  mu: [0.3, 0.5, 0.8]
  weight: [0.5, 2]
  pos_error_mm: [2]
  repeats: 1
