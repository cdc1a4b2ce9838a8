# The turn term (docs/notes/guidance-studies.md "Turning the body to face along the path"): leader 1 on the four
# walking paths at 0.6 m/s (this model's own walk for the prompt; configs/trajectories/walk/slow/) and
# at full size (1.3-1.7 m/s), the defaults (turn_weight 1) against no turn term and other settings, seeds 0-2:
#   lf ablate --config configs/ablate/walk_guidance_turn.yaml --out out/eval_builtin/walk_guidance_turn
# Pinned to the defaults these rows were measured with (turn cap 0.35 rad, skeleton weight 0.5; the
# paper preset's skeleton weight is 0.8, configs/ablate/walk_guidance_turn_bones_leader1.yaml).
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
  # the turn term as this table was measured (on; off by default, walk_guidance_turn_jitter.yaml)
  - guidance.pace.turn_weight=1
  # the floor term as this table was measured (at every step, 0.25; the default is 1 at the last step)
  - guidance.pace.floor_weight=0.25
  - guidance.pace.floor_max_step=100000
  - guidance.pace.turn_max_step=0.35
  - guidance.pace.bone_weight=0.5
  - text=two people walk together, one leading the other.
  - length=150
  - guidance.pace.leader=1
grid:
  - "trajectory = [configs/trajectories/walk/slow/s_curve_0.6.csv] | [configs/trajectories/walk/slow/figure_eight_0.6.csv] | [configs/trajectories/walk/slow/spiral_0.6.csv] | [configs/trajectories/walk/slow/zigzag_0.6.csv] | [configs/trajectories/walk/s_curve.csv] | [configs/trajectories/walk/figure_eight.csv] | [configs/trajectories/walk/spiral.csv] | [configs/trajectories/walk/zigzag.csv]"
variants:
  - "no turn term: guidance.pace.turn_weight=0"
  - "turn 1.0, 0.35 rad a step (the defaults then):"
  - "turn 0.5: guidance.pace.turn_weight=0.5"
  - "turn 1.0, 0.7 rad a step: guidance.pace.turn_max_step=0.7"
  - "turn 1.0, headings smoothed 15: guidance.pace.turn_sigma=15"
  - "turn 1.0, offset smoothed 15: guidance.pace.smooth_sigma=15"
seeds: [0, 1, 2]
metrics: [avg_err_m, leader_foot_skating_ratio, leader_foot_contact_ratio, leader_bone_length_std_m, follower_foot_skating_ratio, penetration_ratio, sample_s]
plot_axis: trajectory
