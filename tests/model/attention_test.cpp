// lf::text::MultiheadAttention against LibTorch's own torch::nn::MultiheadAttention (same packed
// weights): self / cross attention, add_zero_attn, key padding mask, additive causal mask.
#include <torch/torch.h>

#include "lf/core/error.h"
#include "lf/text/clip_text.h"
#include "tests/support/testing.h"

namespace {

using lf::test::AllClose;
using lf::text::MultiheadAttention;
using lf::text::MultiheadAttentionOptions;

constexpr int64_t kE = 32, kH = 4, kB = 3, kTq = 7, kTk = 5;

struct Pair {
  MultiheadAttention ours{nullptr};
  torch::nn::MultiheadAttention ref{nullptr};
};

Pair make_pair(bool zero_attn) {
  Pair p;
  p.ours = MultiheadAttention(MultiheadAttentionOptions(kE, kH).add_zero_attn(zero_attn));
  p.ref = torch::nn::MultiheadAttention(torch::nn::MultiheadAttentionOptions(kE, kH).add_zero_attn(zero_attn));
  torch::NoGradGuard ng;
  p.ours->in_proj_weight.normal_(0, 0.3);
  p.ours->in_proj_bias.normal_(0, 0.1);
  p.ours->out_proj->weight.normal_(0, 0.3);
  p.ours->out_proj->bias.normal_(0, 0.1);
  p.ref->in_proj_weight.copy_(p.ours->in_proj_weight);
  p.ref->in_proj_bias.copy_(p.ours->in_proj_bias);
  p.ref->out_proj->weight.copy_(p.ours->out_proj->weight);
  p.ref->out_proj->bias.copy_(p.ours->out_proj->bias);
  p.ours->eval();
  p.ref->eval();
  return p;
}

/// Reference call with batch-first tensors (LibTorch's module is sequence-first).
torch::Tensor ref_call(Pair& p, const torch::Tensor& q, const torch::Tensor& kv, const torch::Tensor& kpm = {},
                       const torch::Tensor& mask = {}) {
  auto qs = q.transpose(0, 1), kvs = kv.transpose(0, 1);
  return std::get<0>(p.ref->forward(qs, kvs, kvs, kpm, /*need_weights=*/false, mask)).transpose(0, 1);
}

struct Attention : lf::test::SeedingFixture {};

TEST_F(Attention, SelfAttentionWithZeroAttnMatchesLibTorch) {
  auto p = make_pair(true);
  auto x = torch::randn({kB, kTq, kE});
  EXPECT_TRUE(AllClose(p.ours(x, x), ref_call(p, x, x), 1e-5));
}

TEST_F(Attention, CrossAttentionWithPaddingMaskMatchesLibTorch) {
  auto p = make_pair(true);
  auto q = torch::randn({kB, kTq, kE}), kv = torch::randn({kB, kTk, kE});
  auto kpm = torch::zeros({kB, kTk}, torch::kBool);
  kpm[1].narrow(0, 3, 2).fill_(true);
  kpm[2].fill_(true);  // every key padded: only the zero slot remains -> output = out_proj bias
  auto ours = p.ours(q, kv, kpm);
  EXPECT_TRUE(AllClose(ours, ref_call(p, q, kv, kpm), 1e-5));
  EXPECT_TRUE(AllClose(ours[2], p.ours->out_proj->bias.expand({kTq, kE}), 1e-6));
  EXPECT_TRUE(torch::isfinite(ours).all().item<bool>());
}

TEST_F(Attention, ZeroAttnSlotChangesTheOutput) {
  auto with = make_pair(true);
  auto without = make_pair(false);
  torch::NoGradGuard ng;
  auto src = with.ours->named_parameters();
  for (auto& item : without.ours->named_parameters()) item.value().copy_(src[item.key()]);
  auto x = torch::randn({kB, kTq, kE});
  EXPECT_GT(lf::test::diff(with.ours(x, x), without.ours(x, x)).max_abs, 1e-3);
}

TEST_F(Attention, CausalMaskMatchesLibTorchAndBlocksTheFuture) {
  auto p = make_pair(false);
  auto x = torch::randn({kB, kTq, kE});
  auto mask = lf::text::causal_mask(kTq, x.options());
  auto ours = p.ours->forward(x, x, {}, mask);
  EXPECT_TRUE(AllClose(ours, ref_call(p, x, x, {}, mask), 1e-5));
  // changing the last position leaves every earlier output unchanged
  auto x2 = x.clone();
  x2.select(1, kTq - 1).normal_();
  auto ours2 = p.ours->forward(x2, x2, {}, mask);
  EXPECT_EQ(lf::test::diff(ours.narrow(1, 0, kTq - 1), ours2.narrow(1, 0, kTq - 1)).max_abs, 0.0);
}

TEST_F(Attention, RejectsWrongShapes) {
  auto p = make_pair(true);
  auto x = torch::randn({kB, kTq, kE + 1});
  EXPECT_THROW(p.ours(x, x), lf::Error);
  auto q = torch::randn({kB, kTq, kE}), kv = torch::randn({kB + 1, kTk, kE});
  EXPECT_THROW(p.ours(q, kv), lf::Error);
  EXPECT_THROW(MultiheadAttention(MultiheadAttentionOptions(30, 4)), lf::Error);
}

TEST_F(Attention, QuickGeluFormula) {
  auto x = torch::tensor({-2.0f, 0.0f, 1.0f});
  auto expected = torch::tensor({-2.0f * (1.0f / (1.0f + std::exp(3.404f))), 0.0f, 1.0f / (1.0f + std::exp(-1.702f))});
  EXPECT_TRUE(AllClose(lf::text::quick_gelu(x), expected, 1e-6));
}

}  // namespace
