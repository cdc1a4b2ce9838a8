# lf train --config configs/train/builtin.yaml
# The built-in model models/lf-tiny-cmu.pt (models/README.md): the tiny InterGen of tiny_cmu.yaml
# trained longer on the same two real clips, with a word-level text vocabulary built from the
# captions (tokenizer: words) and a 128-id token table instead of CLIP's 49408, so the EMA
# archive is small and carries its vocabulary and normalisation statistics: lf generate needs no
# file from ../shared. Ship it with: cp out/train/builtin/final.ema.pt models/lf-tiny-cmu.pt
source: bvh
data:
  clips:
    - ../shared/data/two_person/cmu_18_01_19_01_walk_shake_hands/18_01.bvh+../shared/data/two_person/cmu_18_01_19_01_walk_shake_hands/19_01.bvh
    - ../shared/data/single_person/aistpp_smpl/template_smpl24.bvh
  captions:
    - "two people walk towards each other, shake hands and walk apart | a person approaches another and they shake right hands | two people meet in the middle and greet each other with a handshake"
    - "two people dance facing each other, mirroring each other's moves | a person break-dances while the other copies the moves like a mirror image"
  joint_maps:
    - configs/data/cmu_smpl22.yaml
    - configs/data/smpl_bvh_smpl22.yaml
  crop_min: 30
  crop_max: 61
  mirror_prob: 0.5
  swap_persons: true
  partner_distance: 1.5
model:
  num_layers: 2
  num_heads: 4
  latent_dim: 64
  ff_size: 128
  dropout: 0.1
  clip_width: 64
  clip_layers: 2
  clip_heads: 4
  text_enc_layers: 2
  text_enc_heads: 4
  text_enc_ff_size: 128
  clip_vocab_size: 128
diffusion:
  diffusion_steps: 1000
  beta_schedule: cosine
optim:
  lr: 0.0005
  weight_decay: 0.00002
  warmup_steps: 20
  cosine: true
  grad_clip: 0.5
  ema_decay: 0.995
t_bar: 700
cond_drop_prob: 0.1
batch_size: 8
steps: 3000
seed: 0
device: cpu
out_dir: out/train/builtin
checkpoint_every: 1000
val_every: 250
val_batch: 8
log_every: 10
stats_samples: 256
tokenizer: words
