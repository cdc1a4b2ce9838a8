# lf heldout --config configs/eval/heldout_builtin.yaml --out out/heldout/builtin
# The built-in model, text only, against the held-out (test) clips of the training set built by
#   lf dataset --config configs/data/lf_mocap.yaml --out data/lf-mocap
# (docs/training.md "Held-out numbers").
base: configs/generate/builtin.yaml
data_root: data/lf-mocap
split: test
max_items: 0
samples: 1
max_frames: 150
