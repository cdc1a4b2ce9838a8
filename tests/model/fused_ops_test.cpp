// lf's CUDA kernels for inference fast mode (lf/kernels/fused_ops.h, inference.kernels) against
// LibTorch's ops: the fused residual add + LayerNorm + AdaLN modulations, a whole block's pair form
// with them, the attention's zero slot applied after one flash call, and where apply_inference
// turns them on. The kernel cases need CUDA and a build with nvcc (skipped elsewhere); the switch's
// cases run everywhere.
#include <torch/torch.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "lf/core/error.h"
#include "lf/model/blocks.h"
#include "lf/kernels/fused_ops.h"
#include "lf/model/inference.h"
#include "lf/model/intergen.h"
#include "lf/text/clip_text.h"
#include "tests/support/testing.h"

namespace {

using lf::kernels::Modulation;

constexpr double kBf16Step = 1.0 / 128;  // bf16 keeps 8 significant bits: one rounding is < 2^-8 relative

bool kernels_here() { return torch::cuda::is_available() && lf::kernels::lf_kernels_built(); }

/// Each element of `got` within one bf16 rounding of `want` (computed in fp32) and nothing left unwritten.
void expect_one_rounding(const torch::Tensor& got, const torch::Tensor& want, const std::string& what) {
  ASSERT_EQ(got.scalar_type(), torch::kBFloat16) << what;
  auto g = got.to(torch::kCPU, torch::kFloat), w = want.to(torch::kCPU, torch::kFloat);
  EXPECT_FALSE(torch::isnan(g).any().item<bool>()) << what << ": unwritten (poisoned) elements";
  // One rounding of w plus the few fp32 ulps by which two LayerNorms' sums may differ.
  auto bound = w.abs() * (kBf16Step / 2) * 1.01 + 1e-5;
  auto over = ((g - w).abs() > bound).sum().item<int64_t>();
  EXPECT_EQ(over, 0) << what << ": max |diff| " << (g - w).abs().max().item<double>();
}

struct FusedAdaLN : lf::test::SeedingFixture {};

/// A block's attention and feed-forward layers in bf16, as inference fast mode casts them.
void to_fast_layers(lf::model::TransformerBlockImpl& b) {
  torch::NoGradGuard ng;
  for (auto* m : {static_cast<torch::nn::Module*>(b.sa_block->attention.get()),
                  static_cast<torch::nn::Module*>(b.ca_block->attention.get()),
                  static_cast<torch::nn::Module*>(b.ffn->linear1.get()), static_cast<torch::nn::Module*>(b.ffn->linear2.get())})
    for (auto& p : m->parameters()) p.set_data(p.data().to(torch::kBFloat16));
}

TEST_F(FusedAdaLN, ResidualAddLayerNormAndBothModulationsAreLibTorchsWithinOneBf16Rounding) {
  if (!kernels_here()) GTEST_SKIP() << "needs CUDA and lf's CUDA kernels (a build with nvcc)";
  const auto dev = torch::Device(torch::kCUDA);
  for (const int64_t D : {128, 1024}) {
    constexpr int64_t kB = 3, kT = 37;  // rows not a multiple of the kernel's 8 per block
    auto f32 = torch::TensorOptions().device(dev);
    auto x = torch::randn({2 * kB, kT, D}, f32) * 3 + 0.5;  // (2B, T, D): [a; b]
    auto res = torch::randn({2 * kB, kT, D}, f32).to(torch::kBFloat16);
    // As the AdaLN linear writes them: scale and shift the two halves of one (B, 2D) product.
    auto ss1 = torch::randn({kB, 2 * D}, f32), ss2 = torch::randn({kB, 2 * D}, f32);
    Modulation m1{ss1.narrow(1, 0, D), ss1.narrow(1, D, D), torch::full_like(res, NAN)};
    Modulation m2{ss2.narrow(1, 0, D), ss2.narrow(1, D, D), torch::full_like(res, NAN)};
    auto h = torch::full_like(x, NAN);
    torch::NoGradGuard ng;
    lf::kernels::fused_adaln(x, res, h, m1, m2, lf::model::kAdaLNEps);
    auto want_h = x + res.to(torch::kFloat);
    EXPECT_TRUE(torch::equal(h, want_h)) << "D " << D << ": h = x + residual, in fp32";
    auto n = lf::model::adaln_normalise(want_h).view({2, kB, kT, D});
    auto s1 = (1 + m1.scale).view({1, kB, 1, D}), s2 = (1 + m2.scale).view({1, kB, 1, D});
    auto want1 = torch::addcmul(m1.shift.reshape({1, kB, 1, D}), n, s1).view({2 * kB, kT, D});
    auto swapped = torch::cat({n.select(0, 1).unsqueeze(0), n.select(0, 0).unsqueeze(0)}, 0);
    auto want2 = torch::addcmul(m2.shift.reshape({1, kB, 1, D}), swapped, s2).view({2 * kB, kT, D});
    expect_one_rounding(m1.out, want1, fmt::format("D {}: the first modulation", D));
    expect_one_rounding(m2.out, want2, fmt::format("D {}: the second modulation, persons swapped", D));
    // Without a residual the kernel normalises x itself and writes one output.
    Modulation m3{m1.scale, m1.shift, torch::full_like(res, NAN)};
    lf::kernels::fused_adaln(x, {}, {}, m3, {}, lf::model::kAdaLNEps);
    auto n0 = lf::model::adaln_normalise(x).view({2, kB, kT, D});
    expect_one_rounding(m3.out, torch::addcmul(m1.shift.reshape({1, kB, 1, D}), n0, s1).view({2 * kB, kT, D}),
                        fmt::format("D {}: no residual", D));
    // The block's last residual add: the same fp32 sums as LibTorch's mixed-dtype add.
    EXPECT_TRUE(torch::equal(lf::kernels::residual_add(x, res), want_h)) << "D " << D << ": residual_add";
  }
}

TEST_F(FusedAdaLN, DoesNotApplyUnderAutogradOrToWidthsItWasNotBuiltFor) {
  auto opt = torch::TensorOptions().device(torch::cuda::is_available() ? torch::kCUDA : torch::kCPU);
  auto x = torch::randn({4, 3, 128}, opt);
  {
    torch::NoGradGuard ng;
    EXPECT_EQ(lf::kernels::fused_adaln_applies(x, true), kernels_here());
    EXPECT_FALSE(lf::kernels::fused_adaln_applies(torch::randn({4, 3, 96}, opt), false));        // width
    EXPECT_FALSE(lf::kernels::fused_adaln_applies(x.to(torch::kBFloat16), false));              // dtype
    EXPECT_FALSE(lf::kernels::fused_adaln_applies(x.transpose(0, 1), false));                   // layout
    EXPECT_FALSE(lf::kernels::fused_adaln_applies(x.to(torch::kCPU), false));                   // device
  }
  EXPECT_FALSE(lf::kernels::fused_adaln_applies(x, true));  // grad mode on: the steered passes need autograd
}

// A block in fast mode: forward_pair with lf's kernels against LibTorch's pair form (bit for bit
// equal to the reference's general form, denoiser_test.cpp), within bf16's rounding of a block.
TEST_F(FusedAdaLN, ABlocksPairFormWithLfKernelsIsLibTorchsWithinBf16) {
  if (!kernels_here()) GTEST_SKIP() << "needs CUDA and lf's CUDA kernels (a build with nvcc)";
  constexpr int64_t kB = 2, kT = 21, kD = 128;
  lf::model::TransformerBlock block(lf::model::BlockOptions(kD, 4, 256).dropout(0));
  {
    torch::NoGradGuard ng;
    for (auto& p : block->parameters()) p.normal_(0, 0.05);
    to_fast_layers(*block);
  }
  block->eval();
  block->to(torch::kCUDA);
  auto x = torch::randn({2 * kB, kT, kD}, torch::kCUDA);
  auto emb = torch::randn({kB, kD}, torch::kCUDA);
  torch::NoGradGuard ng;
  block->lf_kernels = false;
  auto ref = block->forward_pair(x, emb, {});
  block->lf_kernels = true;
  const int64_t launches = lf::kernels::fused_adaln_launches();
  auto got = block->forward_pair(x, emb, {});
  EXPECT_EQ(lf::kernels::fused_adaln_launches() - launches, 3) << "the fused path ran: 3 AdaLN passes a block";
  const double rel = ((got - ref).norm() / (ref - x).norm()).item<double>();  // of the block's update
  EXPECT_LT(rel, 2e-2) << "relative to the block's update";
  EXPECT_TRUE(torch::allclose(got, ref, 5e-2, 5e-2));
}

/// A small denoiser with N(0, 0.05) weights, its attention and feed-forward layers in bf16 as
/// inference fast mode casts them, in eval mode on `dev`.
lf::model::InterDenoiser small_denoiser(int64_t D, int64_t layers, torch::Device dev) {
  lf::model::InterDenoiser net(
      lf::model::DenoiserOptions().latent_dim(D).ff_size(2 * D).num_layers(layers).num_heads(4).dropout(0).text_emb_dim(32));
  torch::NoGradGuard ng;
  for (auto& p : net->parameters()) p.normal_(0, 0.05);
  for (const auto& m : *net->blocks) to_fast_layers(*m->as<lf::model::TransformerBlockImpl>());
  net->eval();
  net->to(dev);
  return net;
}

/// Each AdaLN's emb_layers(emb), in adaln_products' order: (B, L * 8D).
torch::Tensor each_adaln_product(lf::model::InterDenoiser& net, const torch::Tensor& emb) {
  std::vector<torch::Tensor> parts;
  for (const auto& m : *net->blocks)
    for (auto* a : m->as<lf::model::TransformerBlockImpl>()->pair_adalns()) parts.push_back(a->emb_layers->forward(emb));
  return torch::cat(parts, 1);
}

// The stacked product of all AdaLN linears (any device): each AdaLN's own product, and stacked
// again after a weight changes in place or is replaced.
TEST(AdaLNProducts, AreEachAdaLNsProductAndFollowTheWeights) {
  torch::manual_seed(5);
  auto net = small_denoiser(16, 2, torch::kCPU);
  torch::NoGradGuard ng;
  auto emb = torch::randn({3, 16});
  auto got = net->adaln_products(emb);
  ASSERT_EQ(got.sizes(), (std::vector<int64_t>{3, 2 * 4 * 2 * 16}));
  EXPECT_TRUE(torch::allclose(got, each_adaln_product(net, emb), 1e-5, 1e-6));
  auto* b1 = net->blocks[1]->as<lf::model::TransformerBlockImpl>();
  b1->ffn->norm->emb_linear->weight.add_(0.5);  // in place: the version counter moves
  auto after = net->adaln_products(emb);
  EXPECT_GT((after - got).abs().max().item<double>(), 0.1);
  EXPECT_TRUE(torch::allclose(after, each_adaln_product(net, emb), 1e-5, 1e-6));
  b1->sa_block->norm->emb_linear->bias.set_data(torch::randn({2 * 16}));  // replaced: new storage
  EXPECT_TRUE(torch::allclose(net->adaln_products(emb), each_adaln_product(net, emb), 1e-5, 1e-6));
}

// The denoiser's block stack with lf's kernels (the stacked AdaLN product, each block's last
// residual add in the next block's first AdaLN pass) against LibTorch's pair form, within bf16.
TEST_F(FusedAdaLN, TheDenoisersFusedBlockStackIsThePairFormWithinBf16) {
  if (!kernels_here()) GTEST_SKIP() << "needs CUDA and lf's CUDA kernels (a build with nvcc)";
  constexpr int64_t kB = 2, kT = 21, kD = 128, kLayers = 3;
  auto net = small_denoiser(kD, kLayers, torch::kCUDA);
  auto h = torch::randn({2 * kB, kT, kD}, torch::kCUDA);
  auto emb = torch::randn({kB, kD}, torch::kCUDA);
  torch::NoGradGuard ng;
  auto set_kernels = [&](bool on) {
    for (const auto& m : *net->blocks) m->as<lf::model::TransformerBlockImpl>()->lf_kernels = on;
  };
  auto run = [&](bool kernels, int64_t* launches) {
    set_kernels(kernels);
    const int64_t before = lf::kernels::fused_adaln_launches();
    auto out = net->forward_blocks(h, emb, {});
    if (launches) *launches = lf::kernels::fused_adaln_launches() - before;
    return out;
  };
  int64_t launches = 0;
  auto ref = run(false, nullptr);
  auto got = run(true, &launches);
  EXPECT_EQ(launches, 3 * kLayers) << "the fused path ran: 3 AdaLN passes a block";
  EXPECT_LT(((got - ref).norm() / (ref - h).norm()).item<double>(), 2e-2) << "relative to the stack's update";
  // A weight changed in place after a fused call: the stack follows it.
  // (weight.mul_(3) on ca_block.norm moved the stack's update by 0.039 only on an H200, too close to
  // the bound below to tell; this change moves it by about 1.1 on the CPU, another draw of the same
  // shapes.)
  net->blocks[2]->as<lf::model::TransformerBlockImpl>()->ffn->norm->emb_linear->weight.add_(0.05);
  auto ref2 = run(false, nullptr), got2 = run(true, nullptr);
  EXPECT_GT(((ref2 - ref).norm() / (ref - h).norm()).item<double>(), 0.2) << "the change matters";
  EXPECT_LT(((got2 - ref2).norm() / (ref2 - h).norm()).item<double>(), 2e-2);
}

// The identity behind the zero slot, on any device: softmax over [keys, one zero key] times
// [v, 0] = softmax over the keys times sigmoid(logsumexp).
TEST_F(FusedAdaLN, ZeroSlotScaleIsTheSoftmaxWithTheZeroKeyAppended) {
  constexpr int64_t kB = 2, kH = 3, kT = 5, kK = 4, kHd = 16;
  auto dev = torch::cuda::is_available() ? torch::Device(torch::kCUDA) : torch::Device(torch::kCPU);
  auto q = torch::randn({kB, kH, kT, kHd}, torch::kDouble), k = torch::randn({kB, kH, kK, kHd}, torch::kDouble);
  auto v = torch::randn({kB, kH, kK, kHd}, torch::kDouble);
  auto scores = torch::matmul(q, k.transpose(-2, -1)) / 4;                              // (B, H, T, K)
  auto with_slot = torch::cat({scores, torch::zeros({kB, kH, kT, 1}, torch::kDouble)}, -1).softmax(-1);
  auto want = torch::matmul(with_slot.narrow(-1, 0, kK), v).transpose(1, 2).reshape({kB, kT, kH * kHd});
  auto o = torch::matmul(scores.softmax(-1), v);                                       // without the slot
  auto lse = torch::logsumexp(scores, -1);                                             // (B, H, T)
  for (auto dtype : {torch::kFloat, torch::kBFloat16}) {
    auto got = lf::kernels::zero_slot_scale(o.to(dev, dtype), lse.to(dev, torch::kFloat)).to(torch::kCPU, torch::kDouble);
    const double rel = ((got - want).norm() / want.norm()).item<double>();
    EXPECT_LT(rel, dtype == torch::kFloat ? 1e-6 : 1e-2) << c10::toString(dtype);
  }
  // The slot matters here (4 keys): without it the output is far off.
  auto plain = o.transpose(1, 2).reshape({kB, kT, kH * kHd});
  EXPECT_GT(((plain - want).norm() / want.norm()).item<double>(), 0.05);
}

// Each fused backend that returns the log-sum-exp (flash, cuDNN), with the slot applied after it,
// against the fp32 matmul path with the slot concatenated.
TEST_F(FusedAdaLN, TheZeroSlotAfterFlashAndCudnnIsTheConcatenatedSlotWithinBf16) {
  if (!torch::cuda::is_available() || !LF_HAVE_SDPA_LSE) GTEST_SKIP() << "needs CUDA and libtorch >= 2.5";
  constexpr int64_t kE = 256, kH = 2, kB = 3, kT = 33, kKeys = 5;  // head_dim 128, as the full-size denoiser
  lf::text::MultiheadAttention mha(lf::text::MultiheadAttentionOptions(kE, kH).add_zero_attn(true));
  {
    torch::NoGradGuard ng;
    for (auto& p : mha->parameters()) p.normal_(0, 0.1);
  }
  mha->eval();
  mha->to(torch::kCUDA);
  auto q = torch::randn({kB, kT, kE}, torch::kCUDA), kv = torch::randn({kB, kKeys, kE}, torch::kCUDA);
  torch::NoGradGuard ng;
  auto exact = mha->forward(q, kv);  // fp32, matmul-softmax-matmul, the slot concatenated
  mha->to(torch::kBFloat16);
  mha->options.fused(true);
  auto qb = q.to(torch::kBFloat16), kvb = kv.to(torch::kBFloat16);
  auto cat_slot = mha->forward(qb, kvb).to(torch::kFloat);
  const double e_cat = ((cat_slot - exact).norm() / exact.norm()).item<double>();
  // The heads as the module makes them, for the backends one by one.
  auto proj = [&](const torch::Tensor& x, int64_t part, int64_t T) {
    return torch::linear(x, mha->in_proj_weight.narrow(0, part * kE, kE), mha->in_proj_bias.narrow(0, part * kE, kE))
        .view({kB, T, kH, kE / kH}).transpose(1, 2);  // (B, H, T, hd)
  };
  auto qh = proj(qb, 0, kT), kh = proj(kvb, 1, kKeys), vh = proj(kvb, 2, kKeys);
  int ran = 0;
  for (auto backend : {lf::text::SdpBackend::kFlash, lf::text::SdpBackend::kCudnn, lf::text::SdpBackend::kChoice}) {
    torch::Tensor merged;
    try {
      merged = lf::text::zero_slot_attention(qh, kh, vh, 1.0 / std::sqrt(kE / kH), backend);
    } catch (const c10::Error& e) {  // a backend this card or build does not run
      std::printf("backend %d not run here: %s\n", static_cast<int>(backend), e.what_without_backtrace());
      continue;
    }
    if (!merged.defined()) continue;
    ++ran;
    auto got = mha->out_proj->forward(merged).to(torch::kFloat);
    const double e = ((got - exact).norm() / exact.norm()).item<double>();
    EXPECT_LT(e, 2 * e_cat + 2e-3) << "backend " << static_cast<int>(backend) << ": no worse than bf16's own error";
  }
  EXPECT_GE(ran, 1) << "no fused backend ran";
  // Through the module's switch (libtorch's choice of backend).
  mha->options.lse_zero_slot(true);
  auto lse_slot = mha->forward(qb, kvb).to(torch::kFloat);
  EXPECT_LT(((lse_slot - exact).norm() / exact.norm()).item<double>(), 2 * e_cat + 2e-3);
}

// The feed-forward's first product with GELU in the product's epilogue: cuBLASLt's (the tanh form)
// on CUDA, ATen's exact erf GELU after the product elsewhere; either is within the tanh form's
// bound (4.7e-4) of both forms.
TEST(FastLinear, TheGeluEpilogueIsTheTanhFormWithinItsBoundOfTheExactGelu) {
  torch::manual_seed(3);
  auto dev = torch::cuda::is_available() ? torch::Device(torch::kCUDA) : torch::Device(torch::kCPU);
  torch::nn::Linear lin(64, 96);
  lin->to(dev);
  auto x = torch::randn({2, 7, 64}, dev) * 2;
  torch::NoGradGuard ng;
  auto y = lf::kernels::linear_gelu_tanh(lin, x);                                  // (2, 7, 96)
  auto pre = lin->forward(x);
  EXPECT_EQ(y.sizes(), pre.sizes());
  EXPECT_LT((y - torch::gelu(pre, "tanh")).abs().max().item<double>(), 5e-4);
  EXPECT_LT((y - torch::gelu(pre)).abs().max().item<double>(), 5e-4);  // the tanh form's largest error: 4.7e-4
  EXPECT_GT((y - pre).abs().max().item<double>(), 0.1);                 // GELU was applied
  if (!dev.is_cuda()) return;
  // bf16, as fast mode runs it (cuBLASLt's epilogue): within the bf16 roundings of the output and of
  // the reference's own pre-activation (GELU's slope is at most 1.13) of the fp32 GELU (the output's
  // rounding alone is 1.5e-3 short of it on an H200).
  lin->to(torch::kBFloat16);
  auto yb = lf::kernels::linear_gelu_tanh(lin, x.to(torch::kBFloat16)).to(torch::kFloat);
  auto pre_b = lin->forward(x.to(torch::kBFloat16)).to(torch::kFloat);
  auto want = torch::gelu(pre_b);
  constexpr double kGeluMaxSlope = 1.13;
  EXPECT_LT(((yb - want).abs() - (want.abs() + kGeluMaxSlope * pre_b.abs()) * kBf16Step - 1e-3).max().item<double>(), 0);
  EXPECT_GT((yb - pre_b).abs().max().item<double>(), 0.1);  // GELU was applied
}

TEST(FastLinear, Bf16LayersRunAtensLinearAndFp32LayersTheModuleBitForBit) {
  torch::manual_seed(4);
  torch::nn::Linear lin(32, 48);
  auto x = torch::randn({3, 5, 32});
  torch::NoGradGuard ng;
  EXPECT_TRUE(torch::equal(lf::kernels::fast_linear(lin, x), lin->forward(x)));  // exact mode: unchanged
  lin->to(torch::kBFloat16);
  auto xb = x.to(torch::kBFloat16);
  auto got = lf::kernels::fast_linear(lin, xb).to(torch::kFloat), want = lin->forward(xb).to(torch::kFloat);
  EXPECT_TRUE(torch::allclose(got, want, 2e-2, 2e-2));  // bias added in the product's epilogue: one rounding less
}

TEST(InferenceKernels, TheSwitchIsValidatedAndOnlyActsInFastModeOnCuda) {
  lf::model::InferenceConfig cfg;
  EXPECT_EQ(cfg.kernels, "auto");
  cfg.kernels = "triton";
  try {
    cfg.validate();
    ADD_FAILURE() << "kernels: triton was accepted";
  } catch (const lf::Error& e) {
    EXPECT_NE(std::string(e.what()).find("kernels: got \"triton\", expected auto or torch"), std::string::npos) << e.what();
  }
  lf::model::ModelConfig mc = lf::model::ModelConfig::golden_tiny();
  lf::model::InterGen net(mc);
  auto blocks_flag = [&] {
    return net->decoder->net->blocks->ptr(0)->as<lf::model::TransformerBlockImpl>()->lf_kernels;
  };
  cfg.kernels = "auto";
  cfg.precision = "fast";
  auto plan = lf::model::apply_inference(net, cfg, torch::kCPU);  // CPU: LibTorch's ops
  EXPECT_FALSE(plan.lf_kernels);
  EXPECT_FALSE(plan.flash_zero_slot);
  EXPECT_FALSE(blocks_flag());
  if (!torch::cuda::is_available()) return;
  net->to(torch::kCUDA);
  plan = lf::model::apply_inference(net, cfg, torch::kCUDA);
  EXPECT_EQ(plan.lf_kernels, lf::kernels::lf_kernels_built());
  EXPECT_EQ(blocks_flag(), plan.lf_kernels);
  EXPECT_EQ(plan.flash_zero_slot, lf::text::fused_attention_available() && LF_HAVE_SDPA_LSE);
  cfg.kernels = "torch";
  plan = lf::model::apply_inference(net, cfg, torch::kCUDA);
  EXPECT_FALSE(plan.lf_kernels || plan.flash_zero_slot || blocks_flag());
  cfg.kernels = "auto";
  cfg.precision = "exact";  // exact mode keeps the reference's fp32 numbers
  plan = lf::model::apply_inference(net, cfg, torch::kCUDA);
  EXPECT_FALSE(plan.lf_kernels || plan.flash_zero_slot || blocks_flag());
}

}  // namespace
