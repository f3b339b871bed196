# Smoke campaign: about a hundred short trials over a few built-in shapes, well under a
# minute on two cores. `gripsim campaign scenes/campaigns/smoke.yaml`
name: smoke
seed: 2026
shapes: [disk, square, triangle, star, duck, nut]
configurations: {top: 3, sample: 2}    # the 3 best and one from each half of the rest of the rank
selection: {mu: 0.4, pos_error_mm: 2, weight: 1}
conditions:
  mu: [0.3, 0.8]
  weight: [0.5, 1.5]
  pos_error_mm: 1
  repeats: 1
physics:
  hold_s: 0.3
