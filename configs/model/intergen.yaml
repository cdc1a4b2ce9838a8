# InterGen network sizes of the released checkpoint (tr3e/InterGen configs/model.yaml + CLIP ViT-L/14 text tower).
num_layers: 8
num_heads: 8
latent_dim: 1024
ff_size: 2048
input_dim: 262
dropout: 0.1
max_len: 5000
clip_width: 768
clip_layers: 12
clip_heads: 12
clip_vocab_size: 49408
clip_context_length: 77
text_enc_layers: 2
text_enc_heads: 8
text_enc_ff_size: 2048
