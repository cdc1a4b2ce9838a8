# lf generate with the golden tiny InterGen sizes (random reference weights: the demo of today).
model:
  num_layers: 2
  num_heads: 4
  latent_dim: 64
  ff_size: 128
  clip_width: 64
  clip_layers: 2
  clip_heads: 4
  text_enc_layers: 2
  text_enc_heads: 4
  text_enc_ff_size: 128
diffusion:
  strategy: ddim50
  cfg_weight: 3.5
text: Two people are dancing together.
length: 210
seed: 0
# Random weights are not a motion model: the carried, smoothed, velocity-editing guidance that keeps a
# trained model's leader walking (docs/guidance.md) feeds its edits back through a network whose output
# does not depend sensibly on its input, and the sample diverges (circle, seed 3, length 60: leader
# error 6e8 m). The tiny model is guided with the projection settings (lf's earlier defaults, no skeleton or floor
# term), which are stable on any network, on the paper's schedule (guidance.preset: paper; the walking
# schedule's steering through the network needs a network that means something).
guidance:
  preset: paper
  pace:
    carry_edit: false
    smooth_sigma: 0
    edit_velocity: final
    noise: fresh
    bone_weight: 0
    floor_weight: 0
    turn_weight: 0
  # The constraint term's x0 edits, fed back through x_t, diverge on random weights just the same.
  constraints:
    carry_edit: false
