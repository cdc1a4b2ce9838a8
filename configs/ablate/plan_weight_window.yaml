# The constraint term (docs/guidance.md "Contact plans and keep-out zones"): its weight x its window on
# the first five plans of InterControl's all_plans.json, built-in model:
#   lf ablate --config configs/ablate/plan_weight_window.yaml --out out/ablate/plan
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
  - text=two people face each other and shake hands
  - plan=../shared/data/interaction_plans/all_plans.json
grid:
  - "guidance.constraints.weight = 0 | 0.5 | 1"
  - "guidance.constraints.window = [1.0, 0.0] | [0.7, 0.3]"
  - "plan_index = 0 | 1 | 2 | 3 | 4"
seeds: [0]
metrics: [plan_error_m, plan_satisfied_5cm, plan_satisfied_20cm, foot_skating_ratio, bone_length_std_m, penetration_frames, sample_s]
plot_axis: guidance.constraints.weight
