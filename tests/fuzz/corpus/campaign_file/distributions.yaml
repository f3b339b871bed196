name: dist
seed: 7
shapes: [disk, {builtin: star, configurations: {top: 1}}, {file: "*.txt"}]
configurations: {top: 2, sample: 1}
selection: {mu: 0.5, pos_error_mm: 1, weight: 2, eta_mm: 100, generation_mu: 0.2, min_region_mm: 6}
physics: {object_height_mm: 40, solver_iterations: 30, hold_s: 0.25, thumb_torque_nm: 2.5, time_step_s: 0.002}
conditions:
  mu: {uniform: [0.2, 0.9]}
  weight: {choice: [0.5, 1, 2]}
  pos_error_mm: {normal: [1, 0.5], min: 0, max: 3}
  yaw_error_deg: [0, 5]
  samples: 3
  repeats: 2
