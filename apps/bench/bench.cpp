// apps/bench/bench.cpp — speed of InterGen sampling with and without the Leader–Follower guidance:
//   lf_bench [--model configs/model/intergen.yaml] [--checkpoint F] [--frames 210] [--batch 1]
//            [--device cpu|cuda] [--threads 0] [--iters 3] [--warmup 1]
//            [--sample-steps 0] [--samples 3] [--variants unguided,pace,adapter,both] [--breakdown 0|1]
//            [--precision exact|fast] [--tf32 0|1] [--attention auto|fused|matmul] [--cuda-graph 0|1]
//            [--kernels auto|torch] [--profile DIR]
//            [--cfg-weight 3.5] [--mean F] [--std F] [--trajectory F] [--label TEXT] [--markdown F]
//            [--deviation 0|1] [--skip-clear 0|1] [--guidance key=value]...
// Times one denoiser call as the sampler makes it (the doubled classifier-free-guidance batch
// 2 x B, casts and CUDA graph included) and the text encoder at batch B (medians of --iters after
// --warmup). With --sample-steps N > 0, each variant — unguided, Pace Controller only, adapter only,
// both (default guidance, leader 1 on a 1 m circle or --trajectory) — runs a whole DDIM-N sample
// --samples times from the same noise (after one warm-up sample); the JSON reports the median
// seconds per sample (per batch row: ms_per_sample), samples/s, peak CUDA memory and guided /
// unguided. --deviation 1 reports this mode's denoiser output against exact fp32 (relative L2 and
// max abs). --breakdown 1 adds one run of "both" with a synchronising timer around each term.
// Weights are random, N(0, 0.02) everywhere (speed does not depend on them), unless --checkpoint
// names an archive of the --model's sizes. --skip-clear 0 runs the adapter's optimiser at every
// active step, colliding or not (adapter.skip_clear false). --guidance pace.opt_iters=5 (repeatable)
// overrides a field of the guidance config, as `--set guidance.…` does in lf generate. The block
// stack alone, in its general and its pair form: lf_bench_blocks (apps/bench/blocks.cpp). Prints one
// JSON object; --markdown F also writes a table (docs/benchmarks.md). --profile DIR writes a Kineto
// trace of one more sample of each variant (DIR/trace_<variant>.json; scripts/trace_summary.py).
#include <torch/torch.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <set>
#include <string>
#include <vector>

#include "lf/core/allocator.h"
#include "lf/core/error.h"
#include "lf/core/profile.h"
#include "lf/core/random.h"
#include "lf/core/shapes.h"
#include "lf/core/strings.h"
#include "lf/core/threads.h"
#include "lf/core/timer.h"
#include "lf/diffusion/config.h"
#include "lf/core/cuda_graph.h"
#include "lf/experiment/pipeline.h"
#include "lf/guidance/chain.h"
#include "lf/guidance/shapes.h"
#include "lf/io/atomic_file.h"
#include "lf/io/json.h"
#include "lf/io/yaml_config.h"

namespace {

constexpr double kRandomWeightStd = 0.02;  // activations stay O(1) through 8 blocks of width 1024

struct Flags {
  std::string model = "configs/model/intergen.yaml";
  int64_t frames = 210, batch = 1, iters = 3, threads = 0, sample_steps = 0, warmup = 1, samples = 3, breakdown = 0;
  int64_t deviation = 0;  ///< 1: also run one call in exact fp32 and report the difference
  std::string device = "cpu", variants = "unguided,pace,adapter,both";
  std::string mean = "../shared/data/stats/interhuman_262/global_mean.npy";
  std::string std = "../shared/data/stats/interhuman_262/global_std.npy";
  std::string checkpoint, trajectory, label, markdown, profile;
  double cfg_weight = 3.5;
  bool skip_clear = true;  ///< adapter.skip_clear
  std::vector<std::string> guidance_sets;  ///< --guidance "pace.x=v", in order (reported in the JSON)
  lf::guidance::GuidanceConfig guidance;   ///< the defaults with them applied: every guided variant's base
  lf::model::InferenceConfig inference;
};

int64_t to_int(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  long long x = std::strtoll(v.c_str(), &end, 10);
  LF_CHECK(end && *end == '\0' && x >= 0, "lf_bench: --{}: got '{}', expected a non-negative integer", flag, v);
  return x;
}

bool to_bool(const std::string& flag, const std::string& v) {
  LF_CHECK(v == "0" || v == "1", "lf_bench: --{}: got '{}', expected 0 or 1", flag, v);
  return v == "1";
}

Flags parse(int argc, char** argv) {
  Flags f;
  const std::map<std::string, std::string*> strings{
      {"model", &f.model},         {"device", &f.device},   {"mean", &f.mean},
      {"std", &f.std},             {"checkpoint", &f.checkpoint}, {"trajectory", &f.trajectory},
      {"variants", &f.variants},   {"label", &f.label},     {"markdown", &f.markdown}, {"profile", &f.profile},
      {"precision", &f.inference.precision}, {"attention", &f.inference.attention},
      {"kernels", &f.inference.kernels}};
  const std::map<std::string, int64_t*> ints{
      {"frames", &f.frames}, {"batch", &f.batch},     {"iters", &f.iters},     {"threads", &f.threads},
      {"warmup", &f.warmup}, {"samples", &f.samples}, {"breakdown", &f.breakdown}, {"sample-steps", &f.sample_steps},
      {"deviation", &f.deviation}};
  for (int i = 1; i < argc; ++i) {
    std::string k = argv[i];
    LF_CHECK(k.rfind("--", 0) == 0 && i + 1 < argc, "lf_bench: bad argument '{}' (flags take a value)", k);
    std::string v = argv[++i];
    k = k.substr(2);
    if (auto s = strings.find(k); s != strings.end()) *s->second = v;
    else if (auto n = ints.find(k); n != ints.end()) *n->second = to_int(k, v);
    else if (k == "tf32") f.inference.tf32 = to_bool(k, v);
    else if (k == "cuda-graph") f.inference.cuda_graph = to_bool(k, v);
    else if (k == "cfg-weight") f.cfg_weight = std::stod(v);
    else if (k == "skip-clear") f.skip_clear = to_bool(k, v);
    else if (k == "guidance") f.guidance_sets.push_back(v);
    else {
      std::string known = "tf32 cuda-graph cfg-weight skip-clear guidance";
      for (const auto& [name, p] : strings) known += " " + name;
      for (const auto& [name, p] : ints) known += " " + name;
      throw lf::Error("lf_bench: unknown flag --" + k + " (known: " + known + ")");
    }
  }
  f.inference.validate();
  const auto variants = lf::split(f.variants, ",");
  for (size_t i = 0; i < variants.size(); ++i) {  // each is one key of the JSON: a repeat would overwrite it
    const auto& v = variants[i];
    LF_CHECK(v == "unguided" || v == "pace" || v == "adapter" || v == "both",
             "lf_bench: --variants: unknown '{}' (expected unguided, pace, adapter, both)", v);
    LF_CHECK(std::count(variants.begin(), variants.begin() + static_cast<std::ptrdiff_t>(i), v) == 0,
             "lf_bench: --variants: '{}' is listed twice", v);
  }
  lf::io::apply_overrides(f.guidance, f.guidance_sets, "--guidance");  // before the model is built
  LF_CHECK(f.batch >= 1 && f.samples >= 1, "lf_bench: --batch and --samples must be at least 1");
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

std::string markdown_table(const Flags& f, const lf::io::Json& j, const std::vector<std::string>& variants) {
  std::ostringstream md;
  md << "| card | mode | batch | variant | ms / sample | samples / s | peak MiB | vs unguided |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  const auto& v = j.at("variants");
  const double plain = v.contains("unguided") ? v.at("unguided").at("sample_s").as_number() : 0;
  for (const auto& name : variants) {
    const auto& r = v.at(name);
    const double s = r.at("sample_s").as_number();
    md << "| " << (f.label.empty() ? j.at("device").as_string() : f.label) << " | " << j.at("mode").as_string()
       << " | " << f.batch << " | " << name << " | " << fmt::format("{:.1f}", 1e3 * s / static_cast<double>(f.batch))
       << " | " << fmt::format("{:.2f}", static_cast<double>(f.batch) / s) << " | "
       << fmt::format("{:.0f}", r.at("peak_mib").as_number()) << " | "
       << (plain > 0 ? fmt::format("{:.2f}", s / plain) : std::string("—")) << " |\n";
  }
  return md.str();
}

}  // namespace

int main(int argc, char** argv) {
  lf::tune_cpu_allocator();  // as lf does (lf/core/allocator.h)
  try {
    Flags f = parse(argc, argv);
    const auto threads = lf::set_cpu_threads(
        f.threads, f.inference.precision == "fast" ? lf::ProductPool::kIntraOp : lf::ProductPool::kBlas);
    torch::Device dev = lf::parse_device(f.device, "--device");
    const int dev_index = dev.is_cuda() ? std::max<int>(0, dev.index()) : 0;
    lf::model::ModelConfig mc;
    lf::io::load_config(f.model, mc);
    lf::experiment::InterGenPipeline pipe(mc, f.checkpoint, dev);
    if (f.checkpoint.empty()) {
      // InterGen zero-initialises its AdaLN and output layers, so an untrained network returns 0:
      // random weights everywhere make the outputs (and --deviation) mean something. Speed is the same.
      torch::NoGradGuard no_grad;
      torch::manual_seed(0);
      for (auto& p : pipe.net()->parameters()) p.normal_(0, kRandomWeightStd);
    }
    const auto plan = pipe.set_inference(f.inference);
    for (const auto& n : plan.notes) std::fprintf(stderr, "lf_bench: note: %s\n", n.c_str());
    auto gen = lf::make_generator(0);
    const int64_t B = f.batch, F = 2 * mc.input_dim;

    lf::io::Json j = lf::io::Json::object();
    j.set("version", lf::version_string());
    j.set("device", dev.str());
    if (!f.label.empty()) j.set("label", f.label);
    j.set("threads", static_cast<int64_t>(threads.intra_op));
    j.set("blas_threads", static_cast<int64_t>(threads.blas));
    j.set("model", f.model);
    j.set("checkpoint", f.checkpoint.empty() ? std::string("(random weights)") : f.checkpoint);
    j.set("mode", lf::model::describe(plan));
    j.set("frames", f.frames);
    j.set("batch", B);

    auto c = lf::randn({B, mc.clip_width}, gen, dev);  // (B, W) random text embedding
    std::vector<double> den, txt;
    {
      torch::NoGradGuard no_grad;
      auto fn = pipe.cfg_denoiser(c, f.cfg_weight);
      auto x = lf::randn({B, f.frames, F}, gen, dev);  // (B, T, 524)
      auto t = torch::full({B}, 500, torch::TensorOptions().dtype(torch::kInt64).device(dev));
      // Random ids of the model's table, the end-of-text id (the largest) at position 10.
      const int64_t vocab = mc.clip_vocab_size;
      auto tokens = torch::randint(1, vocab - 1, {B, mc.clip_context_length}, gen, torch::kInt64).to(dev);
      tokens.select(1, 10).fill_(vocab - 1);
      for (int64_t i = 0; i < f.warmup + f.iters; ++i) {
        lf::Timer tm;
        auto out = fn(x, t);
        sync(dev);
        if (i >= f.warmup) den.push_back(tm.seconds());
        tm.reset();
        auto e = pipe.encode_tokens(tokens);
        sync(dev);
        if (i >= f.warmup) txt.push_back(tm.seconds());
      }
    }
    if (f.deviation) {
      // The same denoiser call in exact fp32 (matmul attention, no TF32, no graph): how far this mode is.
      torch::NoGradGuard no_grad;
      auto x = lf::randn({B, f.frames, F}, gen, dev);
      auto t = torch::full({B}, 500, torch::TensorOptions().dtype(torch::kInt64).device(dev));
      auto mine = pipe.cfg_denoiser(c, f.cfg_weight)(x, t);
      auto ref_cfg = f.inference;
      ref_cfg.precision = "exact";
      ref_cfg.tf32 = false;
      ref_cfg.attention = "matmul";
      ref_cfg.cuda_graph = false;
      pipe.set_inference(ref_cfg);
      auto ref = pipe.cfg_denoiser(c, f.cfg_weight)(x, t);
      pipe.set_inference(f.inference);
      j.set("deviation_vs_fp32_rel", ((mine - ref).norm() / ref.norm()).item<double>());
      j.set("deviation_vs_fp32_max_abs", (mine - ref).abs().max().item<double>());
    }
    j.set("cfg_batch", f.cfg_weight == 1.0 ? B : 2 * B);
    j.set("adapter_skip_clear", f.skip_clear);
    if (!f.guidance_sets.empty()) {
      std::string joined;
      for (const auto& g : f.guidance_sets) joined += (joined.empty() ? "" : "; ") + g;
      j.set("guidance", joined);
    }
    j.set("denoiser_call_s", median(den));
    j.set("text_encoder_s", median(txt));

    std::vector<std::string> variants;
    const lf::GraphStatus* adapter_graph = nullptr;  // process-wide graphs: they outlive the chains
    std::set<const lf::GraphStatus*> pace_graphs;     // one per flag combination of the x0 edit
    if (f.sample_steps > 0) {
      variants = lf::split(f.variants, ",");
      lf::diffusion::DiffusionConfig dc;
      dc.strategy = "ddim" + std::to_string(f.sample_steps);
      dc.cfg_weight = f.cfg_weight;
      auto xT = lf::randn({B, f.frames, F}, gen, dev);
      auto norm = pipe.has_embedded_stats() ? pipe.embedded_normalizer()
                                            : lf::motion::Normalizer::from_files(f.mean, f.std);
      const auto path = f.trajectory.empty() ? lf::guidance::circle(1.0, f.frames)
                                             : lf::guidance::read_trajectory(f.trajectory, f.frames);
      std::vector<lf::guidance::Trajectory> trajs(static_cast<size_t>(B), path);
      auto sched = lf::diffusion::sampling_schedule(dc);
      auto config_of = [&f](const std::string& v) {
        lf::guidance::GuidanceConfig gc = f.guidance;  // defaults (both terms on, leader 1) + --guidance
        gc.adapter.skip_clear = f.skip_clear;
        gc.pace.enabled = v == "pace" || v == "both";
        gc.adapter.enabled = v == "adapter" || v == "both";
        return gc;
      };
      auto run = [&](const lf::guidance::GuidanceConfig& gc, std::vector<lf::diffusion::StepHook*> extra,
                     bool guided, int64_t* collisions) {
        lf::guidance::GuidanceChain chain(gc, trajs, B, norm, sched.timestep_map, dc.diffusion_steps, 1);
        lf::diffusion::SampleOptions opt;
        if (!extra.empty()) opt.hooks = extra;
        else if (guided) opt.hooks = {&chain};
        sync(dev);
        lf::Timer tm;
        pipe.sample(c, xT, dc, opt, &gen);
        sync(dev);
        if (collisions)
          for (const auto& st : chain.stats()) *collisions += st.collision_frames_before;
        if (chain.adapter() && chain.adapter()->graph_status()) adapter_graph = chain.adapter()->graph_status();
        if (chain.pace())
          for (const auto& g : chain.pace()->graph_statuses()) pace_graphs.insert(g.get());
        return tm.seconds();
      };
      auto vj = lf::io::Json::object();
      for (const auto& v : variants) {
        const auto gc = config_of(v);
        const bool guided = v != "unguided";
        std::vector<double> secs;
        int64_t coll = 0;
        if (dev.is_cuda()) lf::reset_cuda_peak(dev_index);
        for (int64_t i = 0; i <= f.samples; ++i) {  // run 0 warms up
          const double s = run(gc, {}, guided, i == 0 ? &coll : nullptr);
          if (i > 0) secs.push_back(s);
        }
        auto r = lf::io::Json::object();
        r.set("sample_s", median(secs));
        r.set("ms_per_sample", 1e3 * median(secs) / static_cast<double>(B));
        r.set("samples_per_s", static_cast<double>(B) / median(secs));
        r.set("runs", static_cast<int64_t>(secs.size()));
        r.set("peak_mib", dev.is_cuda() ? static_cast<double>(lf::cuda_peak_bytes(dev_index)) / (1 << 20)
                                        : -1.0);
        if (guided) r.set("adapter_collision_frames", coll);
        vj.set(v, r);
        if (!f.profile.empty())
          lf::write_kineto_trace(f.profile + "/trace_" + v + ".json", [&] { run(gc, {}, guided, nullptr); }, dev.is_cuda());
      }
      j.set("sample_steps", f.sample_steps);
      j.set("variants", vj);
      if (vj.contains("unguided"))
        for (const auto& v : variants)
          if (v != "unguided")
            j.set("ratio_" + v, vj.at(v).at("sample_s").as_number() / vj.at("unguided").at("sample_s").as_number());
      if (f.breakdown) {
        lf::guidance::GuidanceChain timed(config_of("both"), trajs, B, norm, sched.timestep_map, dc.diffusion_steps, 1);
        TimedHook pace(timed.pace(), dev), adapter(timed.adapter(), dev);
        const double s = run({}, {&pace, &adapter}, true, nullptr);
        j.set("breakdown_sample_s", s);
        j.set("pace_s", pace.seconds);
        j.set("adapter_s", adapter.seconds);
      }
    }
    const auto& gs = pipe.graph_status();
    j.set("denoiser_graph", fmt::format("{} captures, {} replays{}", gs.captures, gs.replays,
                                        gs.failure.empty() ? "" : ", capture failed: " + gs.failure));
    if (adapter_graph) {
      j.set("adapter_graph", fmt::format("{} captures, {} replays{}", adapter_graph->captures, adapter_graph->replays,
                                         adapter_graph->failure.empty() ? "" : ", capture failed: " + adapter_graph->failure));
    }
    if (!pace_graphs.empty()) {
      int64_t captures = 0, replays = 0;
      std::string failure;
      for (const auto* g : pace_graphs) {
        captures += g->captures;
        replays += g->replays;
        if (failure.empty()) failure = g->failure;
      }
      j.set("pace_graph", fmt::format("{} graphs, {} captures, {} replays{}", pace_graphs.size(), captures, replays,
                                      failure.empty() ? "" : ", capture failed: " + failure));
    }
    std::printf("%s\n", j.dump(-1).c_str());
    if (!f.markdown.empty() && !variants.empty()) lf::io::write_file_atomic(f.markdown, markdown_table(f, j, variants));
    return 0;
  } catch (const lf::Error& e) {
    std::fprintf(stderr, "lf_bench: error: %s\n", e.what());
    return 2;
  }
}
