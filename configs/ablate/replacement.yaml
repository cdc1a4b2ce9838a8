# Pace Controller replacement: root-only vs rigid whole-body translation, noised vs clean target,
# with and without the late x0 optimisation (opt_steps all vs window only).
base: configs/generate/tiny.yaml
set:
  - assets.checkpoint=out/intergen-tiny.pt
  - trajectory=[configs/trajectories/circle_r1.csv]
  - length=120
grid:
  - "guidance.pace.mode = root | rigid"
  - "guidance.pace.noised_target = true | false"
  - "guidance.pace.opt_steps = all | window"
seeds: [0, 1]
