// Inference modes (lf/model/inference.h) through the pipeline's denoiser: fast = bf16 denoiser
// close to fp32 but not equal to it; the fused attention kernel equals matmul-softmax-matmul (zero
// slot and padding mask included) where libtorch has it, and is a printed note where it does not;
// CUDA (when present): CPU = CUDA in fp32, TF32's stated tolerance, a replayed CUDA graph = eager.
#include <torch/torch.h>

#include "lf/core/error.h"
#include "lf/core/random.h"
#include "lf/experiment/pipeline.h"
#include "lf/model/inference.h"
#include "tests/support/testing.h"

namespace {

using lf::experiment::InterGenPipeline;
using lf::model::InferenceConfig;

constexpr int64_t kF = 2 * lf::model::kInputDim;  // 524
constexpr int64_t kFrames = 40;
constexpr double kCfg = 3.5;

lf::model::ModelConfig small_config() {
  auto c = lf::model::ModelConfig::golden_tiny();
  c.clip_vocab_size = 100;
  c.clip_context_length = 12;
  c.max_len = 1000;
  return c;
}

/// A pipeline whose every weight is random (InterGen zero-initialises AdaLN and output layers, so
/// its untrained output would be 0 in every mode).
std::unique_ptr<InterGenPipeline> random_pipeline(torch::Device dev) {
  torch::manual_seed(3);
  auto p = std::make_unique<InterGenPipeline>(small_config(), "", torch::kCPU);
  {
    torch::NoGradGuard ng;
    for (auto& w : p->net()->parameters()) w.normal_(0, 0.1);
  }
  if (dev.is_cuda()) {
    auto moved = std::make_unique<InterGenPipeline>(small_config(), "", dev);
    torch::NoGradGuard ng;
    auto src = p->net()->named_parameters();
    for (auto& kv : moved->net()->named_parameters()) kv.value().copy_(src[kv.key()]);
    return moved;
  }
  return p;
}

InferenceConfig mode(const std::string& precision, const std::string& attention, bool tf32 = false,
                     bool graph = false) {
  InferenceConfig c;
  c.precision = precision;
  c.attention = attention;
  c.tf32 = tf32;
  c.cuda_graph = graph;
  return c;
}

struct Inputs {
  torch::Tensor x, t, cond;  // (B, T, 524), (B,), (B, W)
};
Inputs inputs(int64_t B) {
  auto g = lf::make_generator(11);
  return {lf::randn({B, kFrames, kF}, g), torch::full({B}, 420, torch::kLong),
          lf::randn({B, small_config().clip_width}, g)};
}

torch::Tensor run(InterGenPipeline& p, const Inputs& in, const InferenceConfig& c) {
  p.set_inference(c);
  torch::NoGradGuard ng;
  auto fn = p.cfg_denoiser(in.cond, kCfg);
  return fn(in.x.to(p.device()), in.t.to(p.device())).cpu();  // (B, T, 524)
}

double rel(const torch::Tensor& a, const torch::Tensor& b) {
  return ((a - b).norm() / b.norm()).item<double>();
}

struct Inference : lf::test::SeedingFixture {};

TEST_F(Inference, FastModeRunsTheDenoiserInBf16CloseToFp32ButNotEqual) {
  auto p = random_pipeline(torch::kCPU);
  const auto in = inputs(2);
  auto exact = run(*p, in, mode("exact", "matmul"));
  EXPECT_EQ(p->inference().compute_dtype, torch::kFloat32);
  auto fast = run(*p, in, mode("fast", "matmul"));
  EXPECT_EQ(p->inference().compute_dtype, torch::kBFloat16);
  auto& net = p->net()->decoder->net;
  auto* block = net->blocks[0]->as<lf::model::TransformerBlockImpl>();
  EXPECT_EQ(block->ffn->linear1->weight.scalar_type(), torch::kBFloat16);
  EXPECT_EQ(block->sa_block->attention->in_proj_weight.scalar_type(), torch::kBFloat16);
  // What stays fp32: the input/output layers, AdaLN, the text path; the result the sampler gets.
  EXPECT_EQ(net->motion_embed->weight.scalar_type(), torch::kFloat32);
  EXPECT_EQ(net->out->linear->weight.scalar_type(), torch::kFloat32);
  EXPECT_EQ(block->ffn->norm->emb_layers->parameters()[0].scalar_type(), torch::kFloat32);
  EXPECT_EQ(p->net()->token_embedding->weight.scalar_type(), torch::kFloat32);
  EXPECT_EQ(fast.scalar_type(), torch::kFloat32);
  const double e = rel(fast, exact);
  EXPECT_GT(e, 1e-4) << "fast mode gave fp32's numbers: the bf16 cast did not happen";
  EXPECT_LT(e, 0.05) << "bf16 deviates more than expected";
  // Back to exact: the pipeline kept the fp32 weights, so the numbers are fp32's again, bit for bit.
  auto again = run(*p, in, mode("exact", "matmul"));
  EXPECT_TRUE(torch::equal(again, exact));
}

TEST_F(Inference, FusedAttentionEqualsMatmulOrIsANote) {
  auto p = random_pipeline(torch::kCPU);
  Inputs in = inputs(2);
  if (!lf::text::fused_attention_available()) {
    auto plan = p->set_inference(mode("exact", "fused"));
    EXPECT_FALSE(plan.fused_attention);
    ASSERT_EQ(plan.notes.size(), 1u);
    EXPECT_NE(plan.notes[0].find("scaled_dot_product_attention"), std::string::npos) << plan.notes[0];
    EXPECT_FALSE(p->set_inference(mode("exact", "auto")).fused_attention);
    return;
  }
  auto matmul = run(*p, in, mode("exact", "matmul"));
  auto fused = run(*p, in, mode("exact", "fused"));
  EXPECT_TRUE(p->inference().fused_attention);
  EXPECT_LT((fused - matmul).abs().max().item<double>(), 1e-4 * matmul.abs().max().item<double>());
  // With padding: the mask path of the fused kernel (frames 30.. of sample 1 are padding).
  torch::NoGradGuard ng;
  auto mask = torch::ones({2, kFrames});
  mask.index_put_({1, torch::indexing::Slice(30)}, 0);
  auto cond = torch::cat({in.cond, torch::zeros_like(in.cond)}, 0);
  p->set_inference(mode("exact", "matmul"));
  auto a = p->net()->denoise(torch::cat({in.x, in.x}, 0), torch::cat({in.t, in.t}), cond, torch::cat({mask, mask}));
  p->set_inference(mode("exact", "fused"));
  auto b = p->net()->denoise(torch::cat({in.x, in.x}, 0), torch::cat({in.t, in.t}), cond, torch::cat({mask, mask}));
  EXPECT_LT((a - b).abs().max().item<double>(), 1e-4 * a.abs().max().item<double>());
}

TEST_F(Inference, BadModesAreOneErrorNamingTheField) {
  auto p = random_pipeline(torch::kCPU);
  try {
    p->set_inference(mode("half", "auto"));
    FAIL() << "precision half was accepted";
  } catch (const lf::Error& e) {
    EXPECT_NE(std::string(e.what()).find("precision"), std::string::npos) << e.what();
  }
  EXPECT_THROW(p->set_inference(mode("exact", "flash")), lf::Error);
  auto plan = p->set_inference(mode("exact", "matmul", /*tf32=*/true, /*graph=*/true));
  EXPECT_FALSE(plan.tf32);
  EXPECT_FALSE(plan.cuda_graph);  // CPU: no graphs, silently (the default is on)
  ASSERT_EQ(plan.notes.size(), 1u);
  EXPECT_NE(plan.notes[0].find("tf32"), std::string::npos);
}

TEST_F(Inference, CudaMatchesCpuAndAReplayedGraphMatchesEager) {
  if (!torch::cuda::is_available()) GTEST_SKIP() << "no CUDA device";
  auto cpu = random_pipeline(torch::kCPU);
  auto gpu = random_pipeline(torch::Device(torch::kCUDA, 0));
  const auto in = inputs(2);
  auto ref = run(*cpu, in, mode("exact", "matmul"));
  // fp32 on CUDA (TF32 off): the same numbers up to summation order.
  EXPECT_LT(rel(run(*gpu, in, mode("exact", "matmul")), ref), 1e-5);
  EXPECT_LT(rel(run(*gpu, in, mode("exact", "auto")), ref), 1e-5);
  // TF32 rounds matmul inputs to a 10-bit mantissa: stated tolerance 1e-2 relative.
  EXPECT_LT(rel(run(*gpu, in, mode("exact", "auto", /*tf32=*/true)), ref), 1e-2);
  // A graph replays the captured kernels: equal to eager on every call, for changing inputs.
  auto plan = gpu->set_inference(mode("exact", "auto", false, /*graph=*/true));
  if (!plan.cuda_graph) GTEST_SKIP() << "this build has no CUDA graphs";
  torch::NoGradGuard ng;
  auto dev = gpu->device();
  auto graphed = gpu->cfg_denoiser(in.cond.to(dev), kCfg);
  gpu->set_inference(mode("exact", "auto", false, false));
  auto eager = gpu->cfg_denoiser(in.cond.to(dev), kCfg);
  for (int i = 0; i < 3; ++i) {
    auto x = (in.x * (1.0 + 0.1 * i)).to(dev);
    auto t = torch::full({2}, 100 * (i + 1), torch::kLong).to(dev);
    auto g = graphed(x, t), e = eager(x, t);
    EXPECT_LT((g - e).abs().max().item<double>(), 1e-5 * e.abs().max().item<double>()) << "call " << i;
  }
  torch::cuda::synchronize();
  auto fast = run(*gpu, in, mode("fast", "auto", false, true));
  EXPECT_LT(rel(fast, ref), 0.05);
}

}  // namespace
