# Pace Controller root vs rigid, adapter on / off, on the built-in model (docs/training.md,
# "The built-in model"):
#   lf ablate --config configs/ablate/builtin_guidance.yaml --out out/ablate/builtin_guidance
kind: generate
base: configs/generate/builtin.yaml
set:
  - trajectory=[configs/trajectories/circle_r1.csv]
grid:
  - "guidance.pace.mode = root | rigid"
  - "guidance.adapter.enabled = true | false"
seeds: [0, 1, 2]
