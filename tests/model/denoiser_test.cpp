// Behaviour of the InterGen modules that does not need goldens: state names, zero-init output,
// person-swap symmetry (shared weights), PE table, input validation, gradients w.r.t. x.
#include <torch/torch.h>

#include <set>
#include <vector>

#include "lf/core/error.h"
#include "lf/model/intergen.h"
#include "tests/support/testing.h"

namespace {

using lf::model::InterGen;
using lf::model::ModelConfig;
using lf::test::AllClose;

constexpr int64_t kF = 262;

ModelConfig small_config() {
  ModelConfig c = ModelConfig::golden_tiny();
  c.clip_vocab_size = 100;  // keeps the embedding small
  c.clip_context_length = 12;
  c.max_len = 1000;
  return c;
}

void randomize(torch::nn::Module& m, double std = 0.2) {
  torch::NoGradGuard ng;
  for (auto& p : m.parameters()) p.normal_(0, std);
}

torch::Tensor swap_persons(const torch::Tensor& x) {  // (B, T, 2F) [a | b] -> [b | a]
  return torch::cat({x.narrow(-1, kF, kF), x.narrow(-1, 0, kF)}, -1);
}

struct Denoiser : lf::test::SeedingFixture {};

TEST_F(Denoiser, StateNamesAreTheCheckpointNames) {
  InterGen m(small_config());
  std::set<std::string> names;
  for (const auto& kv : m->named_parameters()) names.insert(kv.key());
  for (const auto& kv : m->named_buffers()) names.insert(kv.key());
  for (const char* key : {"positional_embedding", "token_embedding.weight", "decoder.net.sequence_pos_encoder.pe",
                          "decoder.net.embed_timestep.sequence_pos_encoder.pe",
                          "decoder.net.embed_timestep.time_embed.2.bias",
                          "decoder.net.blocks.1.ca_block.xf_norm.emb_layers.1.weight",
                          "decoder.net.blocks.0.sa_block.attention.in_proj_weight",
                          "decoder.net.blocks.1.ffn.linear2.bias", "decoder.net.out.linear.weight",
                          "clip_transformer.resblocks.1.mlp.c_proj.weight", "clip_transformer.resblocks.0.ln_1.bias",
                          "clipTransEncoder.layers.1.self_attn.out_proj.weight", "clipTransEncoder.layers.0.norm2.weight",
                          "ln_final.weight", "clip_ln.bias"})
    EXPECT_TRUE(names.count(key)) << key;
  EXPECT_EQ(names.size(), 106u);  // golden tiny: 106 tensors with these sizes
}

TEST_F(Denoiser, FreshModelOutputsExactlyZeroAndSoDoesAnAllZeroModel) {
  InterGen m(small_config());
  torch::NoGradGuard ng;
  auto x = torch::randn({2, 9, 2 * kF});
  auto t = torch::tensor({5, 700}, torch::kLong);
  auto cond = torch::randn({2, 64});
  EXPECT_EQ(m->denoise(x, t, cond).abs().max().item<double>(), 0.0);  // zero_module out.linear
  randomize(*m);
  EXPECT_GT(m->denoise(x, t, cond).abs().max().item<double>(), 1e-3);
  for (auto& p : m->parameters()) p.zero_();
  EXPECT_EQ(m->denoise(x, t, cond).abs().max().item<double>(), 0.0);
}

TEST_F(Denoiser, SwappingThePersonsSwapsTheOutput) {
  InterGen m(small_config());
  randomize(*m);
  torch::NoGradGuard ng;
  auto x = torch::randn({2, 11, 2 * kF});
  auto t = torch::tensor({3, 980}, torch::kLong);
  auto cond = torch::randn({2, 64});
  auto mask = torch::ones({2, 11});
  mask[1].narrow(0, 7, 4).zero_();
  auto out = m->denoise(x, t, cond, mask);
  EXPECT_LT(lf::test::diff(m->denoise(swap_persons(x), t, cond, mask), swap_persons(out)).max_rel, 1e-5);
  // and the two persons really interact: changing b changes a's output
  auto x2 = x.clone();
  x2.narrow(-1, kF, kF).normal_();
  EXPECT_GT(lf::test::diff(m->denoise(x2, t, cond, mask).narrow(-1, 0, kF), out.narrow(-1, 0, kF)).max_abs, 1e-4);
}

TEST_F(Denoiser, PositionalTableIsInterleavedSinCos) {
  lf::model::PositionalEncoding pe(8, 50);
  const double w1 = std::exp(-2.0 * std::log(10000.0) / 8);  // i = 1
  EXPECT_NEAR(pe->pe[7][0].item<double>(), std::sin(7.0), 1e-6);
  EXPECT_NEAR(pe->pe[7][1].item<double>(), std::cos(7.0), 1e-6);
  EXPECT_NEAR(pe->pe[7][2].item<double>(), std::sin(7.0 * w1), 1e-6);
  EXPECT_NEAR(pe->pe[7][3].item<double>(), std::cos(7.0 * w1), 1e-6);
}

TEST_F(Denoiser, TextEncoderReadsTheEotRow) {
  InterGen m(small_config());
  randomize(*m, 0.1);
  torch::NoGradGuard ng;
  auto tokens = torch::zeros({2, 12}, torch::kLong);
  tokens[0].narrow(0, 0, 4).copy_(torch::tensor({98, 5, 6, 99}));   // SOT-like, ids, EOT-like (largest)
  tokens[1].narrow(0, 0, 6).copy_(torch::tensor({98, 7, 8, 9, 10, 99}));
  auto cond = m->encode_text(tokens);
  ASSERT_EQ(cond.sizes(), (std::vector<int64_t>{2, 64}));
  auto feats = m->clip_ln(m->clipTransEncoder(m->clip_features(tokens)));
  EXPECT_TRUE(AllClose(cond[0], feats[0][3], 0.0));
  EXPECT_TRUE(AllClose(cond[1], feats[1][5], 0.0));
  // causal CLIP tower: tokens after position 2 do not change clip_features at positions 0..2
  auto t2 = tokens.clone();
  t2[0][3] = 50;
  EXPECT_EQ(lf::test::diff(m->clip_features(t2)[0].narrow(0, 0, 3), m->clip_features(tokens)[0].narrow(0, 0, 3)).max_abs, 0.0);
}

TEST_F(Denoiser, RejectsBadInputsWithClearErrors) {
  InterGen m(small_config());
  torch::NoGradGuard ng;
  auto x = torch::zeros({2, 5, 2 * kF}), cond = torch::zeros({2, 64});
  auto t = torch::tensor({1, 2}, torch::kLong);
  EXPECT_THROW(m->denoise(torch::zeros({2, 5, kF}), t, cond), lf::Error);               // one person only
  EXPECT_THROW(m->denoise(x, torch::tensor({1, 1000}, torch::kLong), cond), lf::Error);  // t >= max_len
  EXPECT_THROW(m->denoise(x, torch::tensor({1.0f, 2.0f}), cond), lf::Error);            // float t
  EXPECT_THROW(m->denoise(x, t, torch::zeros({2, 63})), lf::Error);                     // cond width
  EXPECT_THROW(m->denoise(x, t, cond, torch::ones({2, 4})), lf::Error);                 // mask length
  EXPECT_THROW(m->encode_text(torch::full({1, 12}, 100, torch::kLong)), lf::Error);    // id >= vocab
  EXPECT_THROW(m->encode_text(torch::zeros({1, 13}, torch::kLong)), lf::Error);        // > context
  EXPECT_THROW(m->encode_text(torch::zeros({12}, torch::kLong)), lf::Error);           // not (B, L)
  ModelConfig bad = small_config();
  bad.num_heads = 5;
  EXPECT_THROW(InterGen{bad}, lf::Error);
}

TEST_F(Denoiser, GradientWithRespectToMotionMatchesFiniteDifferences) {
  ModelConfig c = small_config();
  c.num_layers = 1;
  InterGen m(c);
  randomize(*m, 0.3);
  m->to(torch::kDouble);
  auto t = torch::tensor({40}, torch::kLong);
  auto cond = torch::randn({1, 64}, torch::kDouble);
  auto mask = torch::ones({1, 3}, torch::kDouble);
  mask[0][2] = 0;
  auto w = torch::randn({1, 3, 2 * kF}, torch::kDouble);
  auto f = [&](const torch::Tensor& x) { return (m->denoise(x, t, cond, mask) * w).sum(); };
  auto x = torch::randn({1, 3, 2 * kF}, torch::kDouble) * 0.5;
  EXPECT_LT(lf::test::gradcheck_error(f, x.narrow(-1, 0, 2 * kF), 1e-6), 1e-6);
}

// The denoiser's pair form (one LayerNorm for both cross-attention AdaLNs, the swap written by the
// modulation, the AdaLNs written in the layers' dtype, no cast before the residual add) against the
// general block with other = the persons swapped: the same numbers bit for bit, in fp32, with the
// attention and feed-forward weights in bf16 (inference fast mode), with a padding mask, and under
// autograd (the training path, which takes plain ops).
TEST_F(Denoiser, ThePairFormOfABlockIsTheGeneralFormWithThePersonsSwappedBitForBit) {
  constexpr int64_t kB = 3, kT = 7, kD = 32;
  std::vector<torch::Device> devices{torch::kCPU};
  if (torch::cuda::is_available()) devices.emplace_back(torch::kCUDA);  // there the AdaLN stores bf16 itself
  for (const auto& dev : devices) {
    lf::model::TransformerBlock block(lf::model::BlockOptions(kD, 4, 48).dropout(0));
    randomize(*block);
    block->eval();
    block->to(dev);
    auto x = torch::randn({2 * kB, kT, kD}).to(dev);  // (2B, T, D): [a; b]
    auto emb = torch::randn({kB, kD}).to(dev);
    auto kpm = torch::zeros({2 * kB, kT}, torch::kBool);
    kpm[1].narrow(0, 5, 2).fill_(true);
    kpm[kB + 1].narrow(0, 5, 2).fill_(true);
    kpm = kpm.to(dev);
    auto other = torch::cat({x.narrow(0, kB, kB), x.narrow(0, 0, kB)}, 0);  // [b; a]
    for (const bool bf16 : {false, true}) {
      if (bf16) {
        torch::NoGradGuard ng;
        for (auto* m : {static_cast<torch::nn::Module*>(block->sa_block->attention.get()),
                        static_cast<torch::nn::Module*>(block->ca_block->attention.get()),
                        static_cast<torch::nn::Module*>(block->ffn->linear1.get()),
                        static_cast<torch::nn::Module*>(block->ffn->linear2.get())})
          for (auto& p : m->parameters()) p.set_data(p.data().to(torch::kBFloat16));
      }
      for (const auto& mask : {torch::Tensor(), kpm}) {
        const auto where = fmt::format("{}, bf16 {}, mask {}", dev.str(), bf16, mask.defined());
        torch::Tensor general, pair;
        {
          torch::NoGradGuard ng;
          general = block->forward(x, other, emb, mask);
          pair = block->forward_pair(x, emb, mask);
        }
        EXPECT_EQ(pair.scalar_type(), torch::kFloat32);
        EXPECT_TRUE(torch::equal(pair, general)) << where << ": max diff " << (pair - general).abs().max().item<double>();
        auto with_grad = block->forward_pair(x, emb, mask);  // autograd: plain ops, the same numbers
        EXPECT_TRUE(torch::equal(with_grad.detach(), general)) << where << ", autograd path";
      }
    }
    // The swap is real: the same block without it (other = x) gives other numbers.
    torch::NoGradGuard ng;
    EXPECT_FALSE(torch::allclose(block->forward(x, x, emb, {}), block->forward_pair(x, emb, {})));
  }
}

}  // namespace
