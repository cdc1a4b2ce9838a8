# The parts at 0.6 m/s (docs/notes/guidance-studies.md "Is it the pace?"): leader 1 on the four walking paths scaled to
# this model's own walking speed, defaults vs the floor term off, both body terms off, the adapter off,
# the paper-literal window-only edit, half strength after the window, a smoother offset; seeds 0-2:
#   lf ablate --config configs/ablate/walk_guidance_pace_parts.yaml --out out/eval_builtin/walk_guidance_pace_parts
kind: generate
base: configs/generate/builtin.yaml
set:
  # builtin.yaml's guidance when this table was measured: the paper's schedule with the x0 edit
  # stopped before the last step and that step steered (guidance.preset: walk, the defaults since,
  # also drops the skeleton term and plants the follower's feet; docs/guidance.md "Presets")
  - guidance.preset=paper
  - "guidance.pace.window=[0.7,0.01]"
  - guidance.pace.opt_steps=window
  - "guidance.pace.steer_window=[0,0]"
  - guidance.pace.steer_iters=2
  # the library's Pace defaults as these tables measured them (today's paper preset;
  # docs/notes/guidance-studies.md "Steering the leader's walk")
  - guidance.pace.window=[0.7,0.3]
  - guidance.pace.opt_steps=all
  - guidance.pace.steer_window=[0.5,0]
  - guidance.pace.steer_iters=0
  - guidance.adapter.num_steps=6   # the adapter as measured (6 runs x 30 iterations, lr 0.02; the defaults are 2 x 15, lr 0.04)
  - guidance.adapter.iters=30
  - guidance.adapter.lr=0.02
  # the floor term as this table was measured (at every step, 0.25; the default is 1 at the last step)
  - guidance.pace.floor_weight=0.25
  - guidance.pace.floor_max_step=100000
  - text=two people walk together, one leading the other.
  - length=150
  - guidance.pace.leader=1
grid:
  - "trajectory = [configs/trajectories/walk/slow/s_curve_0.6.csv] | [configs/trajectories/walk/slow/figure_eight_0.6.csv] | [configs/trajectories/walk/slow/spiral_0.6.csv] | [configs/trajectories/walk/slow/zigzag_0.6.csv]"
variants:
  - "guided (defaults):"
  - "no floor term: guidance.pace.floor_weight=0"
  - "no body terms: guidance.pace.floor_weight=0; guidance.pace.bone_weight=0"
  - "adapter off: guidance.adapter.enabled=false"
  - "window only (paper-literal): guidance.pace.bone_weight=0; guidance.pace.floor_weight=0; guidance.pace.opt_steps=window; guidance.pace.mode=root; guidance.pace.carry_edit=false; guidance.pace.smooth_sigma=0; guidance.pace.edit_velocity=final"
  - "half strength after the window: guidance.pace.late_scale=0.5"
  - "smoother offset (sigma 15): guidance.pace.smooth_sigma=15"
seeds: [0, 1, 2]
metrics: [avg_err_m, leader_foot_skating_ratio, leader_foot_contact_ratio, leader_bone_length_std_m, follower_foot_skating_ratio, penetration_ratio, sample_s]
plot_axis: trajectory
