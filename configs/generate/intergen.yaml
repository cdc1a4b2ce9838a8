# lf generate with InterGen's released model (convert intergen.ckpt first: docs/model.md).
model:
  num_layers: 8
  num_heads: 8
  latent_dim: 1024
  ff_size: 2048
  clip_width: 768
  clip_layers: 12
  clip_heads: 12
  text_enc_layers: 2
  text_enc_heads: 8
  text_enc_ff_size: 2048
diffusion:
  strategy: ddim50
  cfg_weight: 3.5
assets:
  checkpoint: checkpoints/intergen.lf.pt
text: Two people are dancing together.
length: 210
seed: 0
