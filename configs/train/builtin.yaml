# lf train --config configs/train/builtin.yaml
# The built-in model models/lf-mocap.pt (models/README.md): an InterGen trained from scratch on lf's
# real-data training set, built first with
#   lf dataset --config configs/data/lf_mocap.yaml --out data/lf-mocap
# (906+ Bandai-Namco pairs, 282 SBU Kinect interactions, the CMU walk + handshake; held-out split).
# A word-level text vocabulary of the training captions (tokenizer: words) and a 512-id token
# table instead of CLIP's 49408 keep the archive small; it carries the vocabulary and the
# normalisation statistics, so lf generate needs no file from ../shared.
# Ship it with: cp out/train/builtin/final.ema.pt models/lf-mocap.pt
source: interhuman
interhuman:
  data_root: data/lf-mocap
  split: train
  min_length: 30
  max_length: 160
  mirror: true
  cache: true
  # Time stretch (docs/training.md): the data's walks move at about 1.05 m/s (median of their 1 s
  # windows; 90th percentile 1.41) and its runs at about 3 m/s; played 0.8-1.5 times as fast they
  # cover the 1.3-1.7 m/s of walking paths with a quicker step instead of a slide.
  speed: [0.8, 1.5]
val_split: val
model:
  num_layers: 4
  num_heads: 4
  latent_dim: 192
  ff_size: 384
  dropout: 0.1
  max_len: 1000
  clip_width: 128
  clip_layers: 2
  clip_heads: 4
  text_enc_layers: 2
  text_enc_heads: 4
  text_enc_ff_size: 256
  clip_vocab_size: 512
diffusion:
  diffusion_steps: 1000
  beta_schedule: cosine
optim:
  lr: 0.0004
  weight_decay: 0.00002
  warmup_steps: 200
  cosine: true
  grad_clip: 0.5
  ema_decay: 0.999
t_bar: 700
cond_drop_prob: 0.1
batch_size: 64
data_workers: 12
steps: 12000
seed: 0
device: cuda
tf32: true
out_dir: out/train/builtin
checkpoint_every: 4000
val_every: 1000
val_batch: 64
log_every: 50
stats_samples: 2048
tokenizer: words
