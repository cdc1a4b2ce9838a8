# lf heldout --config configs/eval/heldout_builtin_planted.yaml --out out/heldout/builtin_planted
# The built-in model text only, as configs/eval/heldout_builtin.yaml, with two sampler terms that
# need no path (docs/guidance.md "Planting the feet, and a text-only pair kept apart"): the foot-plant
# term (4 gradient steps through the network at the last step: planted feet do not slide) and the
# adapter without a path (person 2 kept out of person 1: one smooth offset, sigma 30 frames, at 3
# steps from t/T = 0.7 to the last, 30 iterations each). The
# adapter also keeps apart the pairs whose prompt asks for contact (hug, push, ...): leave
# adapter.text_only off for those. Held-out numbers in docs/training.md "Held-out numbers".
base: configs/generate/builtin.yaml
set:
  - guidance.preset=paper           # the feet term as measured: both people, the last step, text only too
  - guidance.feet.enabled=true
  - guidance.feet.iters=4
  - guidance.adapter.text_only=true
  - guidance.adapter.smooth_sigma=30
  - guidance.adapter.iters=30
  - guidance.adapter.num_steps=3
data_root: data/lf-mocap
split: test
max_items: 0
samples: 1
max_frames: 150
