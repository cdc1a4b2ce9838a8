// apps/bench/blocks.cpp — the denoiser's block stack alone, timed in its two forms on one device:
//   lf_bench_blocks [--device cuda] [--batch 64] [--frames 210] [--iters 5] [--warmup 2]
//                   [--precision exact|fast] [--tf32 0|1] [--attention auto|fused|matmul]
//                   [--kernels auto|torch] [--profile DIR]
// Full-size InterGen (lf::model::ModelConfig's defaults), random N(0, 0.02) weights, eager (no CUDA
// graph: at large batches the kernels, not their launches, take the time). The states are those of
// the sampler's classifier-free-guidance batch: 2 x --batch samples, two persons each. Times the 8
// blocks in the general form (other = the persons swapped, copied) and in the pair form the denoiser
// runs (TransformerBlock::forward_pair), then one whole
// denoiser call; prints one JSON line with the medians and the largest difference of the two forms.
// With --kernels auto (the default) in fast mode on CUDA, the pair form and the call are timed
// again with LibTorch's ops only (kernels: torch), in the same process, with the two outputs'
// largest and relative difference. --profile DIR writes a Kineto trace of one pair-form stack
// (trace_pair_<kernels>.json, each setting) for scripts/trace_summary.py.
// Links lf::model only, so it builds in a fraction of lf_bench's time (docs/benchmarks.md).
#include <torch/torch.h>

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "lf/core/allocator.h"
#include "lf/core/error.h"
#include "lf/core/profile.h"
#include "lf/core/random.h"
#include "lf/core/shapes.h"
#include "lf/core/timer.h"
#include "lf/model/inference.h"
#include "lf/model/intergen.h"

namespace {

constexpr double kRandomWeightStd = 0.02;
constexpr int64_t kTimestep = 500;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

template <class F>
double timed(torch::Device dev, int64_t warmup, int64_t iters, F&& f) {
  std::vector<double> secs;
  for (int64_t i = 0; i < warmup + iters; ++i) {
    if (dev.is_cuda()) torch::cuda::synchronize();
    lf::Timer tm;
    f();
    if (dev.is_cuda()) torch::cuda::synchronize();
    if (i >= warmup) secs.push_back(tm.seconds());
  }
  return median(secs);
}

int64_t to_int(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  const long long x = std::strtoll(v.c_str(), &end, 10);
  LF_CHECK(end && *end == '\0' && x >= 1, "lf_bench_blocks: --{}: got '{}', expected a positive integer", flag, v);
  return x;
}

}  // namespace

int main(int argc, char** argv) {
  lf::tune_cpu_allocator();  // as lf does (lf/core/allocator.h)
  try {
    std::string device = "cuda", profile_dir;
    int64_t batch = 64, frames = 210, iters = 5, warmup = 2;
    lf::model::InferenceConfig inference;
    for (int i = 1; i < argc; i += 2) {
      const std::string k = argv[i];
      LF_CHECK(k.rfind("--", 0) == 0 && i + 1 < argc, "lf_bench_blocks: bad argument '{}' (flags take a value)", k);
      const std::string v = argv[i + 1];
      if (k == "--device") device = v;
      else if (k == "--batch") batch = to_int("batch", v);
      else if (k == "--frames") frames = to_int("frames", v);
      else if (k == "--iters") iters = to_int("iters", v);
      else if (k == "--warmup") warmup = to_int("warmup", v);
      else if (k == "--precision") inference.precision = v;
      else if (k == "--attention") inference.attention = v;
      else if (k == "--kernels") inference.kernels = v;
      else if (k == "--profile") profile_dir = v;
      else if (k == "--tf32") {
        LF_CHECK(v == "0" || v == "1", "lf_bench_blocks: --tf32: got '{}', expected 0 or 1", v);
        inference.tf32 = v == "1";
      }
      else throw lf::Error("lf_bench_blocks: unknown flag " + k +
                           " (known: device batch frames iters warmup precision attention tf32 kernels profile)");
    }
    inference.cuda_graph = false;
    const torch::Device dev = lf::parse_device(device, "--device");
    lf::model::ModelConfig mc;  // full-size InterGen
    lf::model::InterGen net(mc);
    {
      torch::NoGradGuard no_grad;
      torch::manual_seed(0);
      for (auto& p : net->parameters()) p.normal_(0, kRandomWeightStd);
    }
    net->eval();
    net->to(dev);
    const auto plan = lf::model::apply_inference(net, inference, dev);
    torch::NoGradGuard no_grad;
    auto gen = lf::make_generator(0);
    const int64_t Bc = 2 * batch, D = mc.latent_dim;   // the CFG batch
    auto h = lf::randn({2 * Bc, frames, D}, gen, dev);  // (2Bc, T, D): [a; b]
    auto emb = lf::randn({Bc, D}, gen, dev);            // (Bc, D)
    auto& blocks = *net->decoder->net->blocks;
    auto stack = [&](bool pair) {
      if (pair) return net->decoder->net->forward_blocks(h, emb, {});  // the denoiser's own path
      auto x = h;
      for (const auto& m : blocks)
        x = m->as<lf::model::TransformerBlockImpl>()->forward(x, torch::cat({x.narrow(0, Bc, Bc), x.narrow(0, 0, Bc)}, 0), emb, {});
      return x;  // (2Bc, T, D)
    };
    const double general = timed(dev, warmup, iters, [&] { stack(false); });
    const double pair = timed(dev, warmup, iters, [&] { stack(true); });
    const double diff = (stack(true) - stack(false)).abs().max().item<double>();
    auto x = lf::randn({Bc, frames, 2 * mc.input_dim}, gen, dev);  // (Bc, T, 524)
    auto t = torch::full({Bc}, kTimestep, torch::TensorOptions().dtype(torch::kInt64).device(dev));
    auto cond = lf::randn({Bc, mc.clip_width}, gen, dev);           // (Bc, W)
    const double call = timed(dev, warmup, iters, [&] { net->denoise(x, t, cond); });
    if (!profile_dir.empty()) lf::write_kineto_trace(profile_dir + "/trace_pair_" + inference.kernels + ".json", [&] { stack(true); }, dev.is_cuda());
    // The same pair form and call with LibTorch's ops only, where lf's kernels ran above.
    std::string ab = "";
    if (plan.lf_kernels || plan.flash_zero_slot) {
      auto with = stack(true);
      auto torch_only = inference;
      torch_only.kernels = "torch";
      lf::model::apply_inference(net, torch_only, dev);
      const double pair_torch = timed(dev, warmup, iters, [&] { stack(true); });
      const double call_torch = timed(dev, warmup, iters, [&] { net->denoise(x, t, cond); });
      auto without = stack(true);
      if (!profile_dir.empty()) lf::write_kineto_trace(profile_dir + "/trace_pair_torch.json", [&] { stack(true); }, dev.is_cuda());
      const double kd = (with - without).abs().max().item<double>();
      const double kr = ((with - without).norm() / without.norm()).item<double>();
      ab = fmt::format(", \"blocks_pair_torch_s\": {:.6f}, \"denoiser_call_torch_s\": {:.6f}, "
                       "\"kernels_max_abs_diff\": {:g}, \"kernels_rel_diff\": {:g}",
                       pair_torch, call_torch, kd, kr);
    }
    std::printf("{\"device\": \"%s\", \"mode\": \"%s\", \"batch\": %lld, \"cfg_batch\": %lld, \"frames\": %lld, "
                "\"blocks_general_s\": %.6f, \"blocks_pair_s\": %.6f, \"blocks_max_abs_diff\": %g, "
                "\"denoiser_call_s\": %.6f%s}\n",
                dev.str().c_str(), lf::model::describe(plan).c_str(), static_cast<long long>(batch),
                static_cast<long long>(Bc), static_cast<long long>(frames), general, pair, diff, call, ab.c_str());
    return 0;
  } catch (const lf::Error& e) {
    std::fprintf(stderr, "lf_bench_blocks: error: %s\n", e.what());
    return 2;
  }
}
