// apps/bench/bench.cpp — speed of the InterGen pieces at a given size, on CPU or CUDA:
//   lf_bench [--model configs/model/intergen.yaml] [--frames 210] [--batch 1] [--iters 3]
//            [--threads 2] [--device cpu|cuda] [--sample-steps 0] [--warmup 1]
//            [--guidance 0|1] [--mean global_mean.npy] [--std global_std.npy]
//            [--checkpoint F] [--trajectory F]
// One denoiser call is timed at batch 2*B (the doubled classifier-free-guidance batch), the text
// encoder at batch B, and optionally a whole DDIM sample of --sample-steps steps. With
// --guidance 1 the same sample (same noise) is run again with the default Leader–Follower
// guidance (Pace Controller + adapter, leader 1 on a 1 m circle) twice: once with a synchronising
// timer around each term (pace_s, adapter_s, guided_timed_sample_s), once without
// (guided_sample_s, the time a user sees). Weights are random (speed does not depend on them) unless
// --checkpoint names an archive of the --model's sizes (e.g. the built-in model, whose embedded
// statistics then replace --mean/--std): the guidance's cost depends on what it finds (collisions to
// resolve), and random weights give garbage motion. --trajectory replaces the 1 m circle. Prints one
// JSON object (docs/benchmarks.md).
#include <torch/torch.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "lf/core/error.h"
#include "lf/core/random.h"
#include "lf/core/shapes.h"
#include "lf/core/timer.h"
#include "lf/diffusion/config.h"
#include "lf/experiment/pipeline.h"
#include "lf/guidance/chain.h"
#include "lf/guidance/shapes.h"
#include "lf/io/json.h"
#include "lf/io/yaml_config.h"

namespace {

struct Flags {
  std::string model = "configs/model/intergen.yaml";
  int64_t frames = 210, batch = 1, iters = 3, threads = 0, sample_steps = 0, warmup = 1, guidance = 0;
  std::string device = "cpu";
  std::string mean = "../shared/data/stats/interhuman_262/global_mean.npy";
  std::string std = "../shared/data/stats/interhuman_262/global_std.npy";
  std::string checkpoint, trajectory;
};

int64_t to_int(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  long long x = std::strtoll(v.c_str(), &end, 10);
  LF_CHECK(end && *end == '\0' && x >= 0, "lf_bench: --{}: got '{}', expected a non-negative integer", flag, v);
  return x;
}

Flags parse(int argc, char** argv) {
  Flags f;
  for (int i = 1; i < argc; ++i) {
    std::string k = argv[i];
    LF_CHECK(k.rfind("--", 0) == 0 && i + 1 < argc, "lf_bench: bad argument '{}' (flags take a value)", k);
    std::string v = argv[++i];
    k = k.substr(2);
    if (k == "model") f.model = v;
    else if (k == "device") f.device = v;
    else if (k == "frames") f.frames = to_int(k, v);
    else if (k == "batch") f.batch = to_int(k, v);
    else if (k == "iters") f.iters = to_int(k, v);
    else if (k == "threads") f.threads = to_int(k, v);
    else if (k == "sample-steps") f.sample_steps = to_int(k, v);
    else if (k == "warmup") f.warmup = to_int(k, v);
    else if (k == "guidance") f.guidance = to_int(k, v);
    else if (k == "mean") f.mean = v;
    else if (k == "std") f.std = v;
    else if (k == "checkpoint") f.checkpoint = v;
    else if (k == "trajectory") f.trajectory = v;
    else throw lf::Error("lf_bench: unknown flag --" + k +
                         " (known: model frames batch iters threads device sample-steps warmup guidance mean std "
                         "checkpoint trajectory)");
  }
  return f;
}

void sync(torch::Device d) {
  if (d.is_cuda()) torch::cuda::synchronize();
}

/// Forwards to a guidance term and adds up the wall time spent in it (synchronised on CUDA).
struct TimedHook : lf::diffusion::StepHook {
  lf::diffusion::StepHook* inner;
  torch::Device dev;
  double seconds = 0;
  TimedHook(lf::diffusion::StepHook* h, torch::Device d) : inner(h), dev(d) {}
  void before_model(lf::diffusion::StepState& s) override { timed([&] { inner->before_model(s); }); }
  void after_model(lf::diffusion::StepState& s) override { timed([&] { inner->after_model(s); }); }
  template <class F>
  void timed(F&& f) {
    sync(dev);
    lf::Timer t;
    f();
    sync(dev);
    seconds += t.seconds();
  }
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  try {
    Flags f = parse(argc, argv);
    if (f.threads > 0) torch::set_num_threads(static_cast<int>(f.threads));
    torch::Device dev = lf::parse_device(f.device, "--device");
    lf::model::ModelConfig mc;
    lf::io::load_config(f.model, mc);
    lf::experiment::InterGenPipeline pipe(mc, f.checkpoint, dev);
    auto gen = lf::make_generator(0);
    const int64_t B = f.batch, F = 2 * mc.input_dim;
    std::vector<double> den, txt;
    {
      torch::InferenceMode guard;
      auto x = lf::randn({2 * B, f.frames, F}, gen, dev);
      auto t = torch::full({2 * B}, 500, torch::TensorOptions().dtype(torch::kInt64).device(dev));
      auto cond = lf::randn({2 * B, mc.clip_width}, gen, dev);
      // Random ids of the model's table, the end-of-text id (the largest) at position 10.
      const int64_t vocab = mc.clip_vocab_size;
      auto tokens = torch::randint(1, vocab - 1, {B, mc.clip_context_length}, gen, torch::kInt64).to(dev);
      tokens.select(1, 10).fill_(vocab - 1);
      for (int64_t i = 0; i < f.warmup + f.iters; ++i) {
        lf::Timer tm;
        auto out = pipe.net()->denoise(x, t, cond);
        sync(dev);
        if (i >= f.warmup) den.push_back(tm.seconds());
        tm.reset();
        auto c = pipe.encode_tokens(tokens);
        sync(dev);
        if (i >= f.warmup) txt.push_back(tm.seconds());
      }
    }
    lf::io::Json j = lf::io::Json::object();
    j.set("version", lf::version_string());
    j.set("device", dev.str());
    j.set("threads", static_cast<int64_t>(torch::get_num_threads()));
    j.set("model", f.model);
    j.set("checkpoint", f.checkpoint.empty() ? std::string("(random weights)") : f.checkpoint);
    j.set("frames", f.frames);
    j.set("cfg_batch", 2 * B);
    j.set("denoiser_call_s", median(den));
    j.set("text_encoder_s", median(txt));
    if (f.sample_steps > 0) {
      // Sampling runs under the sampler's own NoGradGuard (guidance terms need autograd, which
      // inference-mode tensors do not allow), the same for the unguided and the guided run.
      lf::diffusion::DiffusionConfig dc;
      dc.strategy = "ddim" + std::to_string(f.sample_steps);
      auto c = lf::randn({B, mc.clip_width}, gen, dev);
      auto xT = lf::randn({B, f.frames, F}, gen, dev);
      lf::Timer tm;
      auto res = pipe.sample(c, xT, dc, {}, &gen);
      sync(dev);
      const double plain = tm.seconds();
      j.set("sample_steps", f.sample_steps);
      j.set("sample_s", plain);
      if (f.guidance) {
        auto norm = pipe.has_embedded_stats() ? pipe.embedded_normalizer()
                                              : lf::motion::Normalizer::from_files(f.mean, f.std);
        lf::guidance::GuidanceConfig gc;  // defaults: both terms on, leader 1
        const auto path = f.trajectory.empty() ? lf::guidance::circle(1.0, f.frames)
                                               : lf::guidance::read_trajectory(f.trajectory, f.frames);
        std::vector<lf::guidance::Trajectory> trajs(static_cast<size_t>(B), path);
        auto sched = lf::diffusion::sampling_schedule(dc);
        auto make_chain = [&] {
          return lf::guidance::GuidanceChain(gc, trajs, B, norm, sched.timestep_map, dc.diffusion_steps, 1);
        };
        // First with a synchronising timer around each term (the breakdown; also warms up), then
        // the same sample again without the timers: the guided time users see.
        auto timed_chain = make_chain();
        TimedHook pace(timed_chain.pace(), dev), adapter(timed_chain.adapter(), dev);
        lf::diffusion::SampleOptions opt;
        opt.hooks = {&pace, &adapter};
        tm.reset();
        pipe.sample(c, xT, dc, opt, &gen);
        sync(dev);
        const double timed = tm.seconds();
        auto chain = make_chain();
        opt.hooks = {&chain};
        tm.reset();
        pipe.sample(c, xT, dc, opt, &gen);
        sync(dev);
        const double guided = tm.seconds();
        int64_t coll = 0;
        for (const auto& st : chain.stats()) coll += st.collision_frames_before;
        j.set("guided_sample_s", guided);
        j.set("guided_timed_sample_s", timed);
        j.set("pace_s", pace.seconds);
        j.set("adapter_s", adapter.seconds);
        j.set("adapter_collision_frames", coll);
        j.set("guidance_overhead", (guided - plain) / plain);
        j.set("guidance_hooks_share", (pace.seconds + adapter.seconds) / plain);
      }
    }
    std::printf("%s\n", j.dump(-1).c_str());
    return 0;
  } catch (const lf::Error& e) {
    std::fprintf(stderr, "lf_bench: error: %s\n", e.what());
    return 2;
  }
}
