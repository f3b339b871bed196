# Closing the loop, step 1 of `make loop` (tools/loop.sh): the campaign the weights
# are learned from. Seven built-in shapes, every other one in alphabetical order (the other
# seven are the test set of loop_test_sum.yaml and loop_test_learned.yaml, never seen here);
# their four best configurations by the plain sum and one from each of four strata of the
# rest (so that bad grips are tried too), under six conditions. At most 336 trials.
name: loop-learn
seed: 20261216
shapes: [brick, calliper, duck, lshape, rabbit, spoon, star]
configurations: {top: 4, sample: 4}
selection: {mu: 0.4, pos_error_mm: 2, weight: 1}
conditions:
  mu: [0.3, 0.5, 0.8]
  weight: [0.5, 2]
  pos_error_mm: [2]
  repeats: 1
