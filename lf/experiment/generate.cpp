#include "lf/experiment/generate.h"
#include "lf/experiment/followers.h"
#include "lf/experiment/long_take.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <set>
#include <tuple>

#include "lf/core/error.h"
#include "lf/core/random.h"
#include "lf/core/shapes.h"
#include "lf/core/threads.h"
#include "lf/core/timer.h"
#include "lf/experiment/config_json.h"
#include "lf/experiment/pipeline.h"
#include "lf/guidance/chain.h"
#include "lf/guidance/pace_controller.h"
#include "lf/io/npy.h"
#include "lf/io/yaml_config.h"
#include "lf/motion/features.h"
#include "lf/text/unicode.h"

namespace fs = std::filesystem;

namespace lf::experiment {

constexpr double kDivergedM = 1000;  ///< a joint this far from the origin means the sample diverged

void AssetsConfig::visit_fields(FieldVisitor& v) {
  v.field("checkpoint", checkpoint, {"converted InterGen weights (scripts/convert_intergen.py output)"});
  v.field("vocab", vocab, {"CLIP BPE vocabulary bpe_simple_vocab_16e6.txt.gz"});
  v.field("mean", mean, {"normalisation mean NPY (262,)"});
  v.field("std", std, {"normalisation std NPY (262,)"});
}

void GenerateConfig::visit_fields(FieldVisitor& v) {
  v.group("model", model, "network sizes (configs/model/*.yaml)");
  v.group("diffusion", diffusion, "schedule and sampler");
  v.group("assets", assets, "weights, vocabulary and statistics files");
  v.group("inference", inference, "how the network runs: exact fp32 or fast bf16, TF32, attention kernel, CUDA graphs");
  v.group("guidance", guidance, "Leader-Follower guidance (used when trajectory is set; docs/guidance.md)");
  v.field("trajectory", trajectory,
          {"leader root-path file(s) .csv/.json/.npy: one for leader 1|2, two (person 1, 2) for both; [] = text only"});
  v.field("plan", plan,
          {"joint contact / avoidance plan, JSON like InterControl's all_plans.json (docs/guidance.md); \"\" = none"});
  v.field("plan_index", plan_index, {"which plan of the plan file", Range{0, 1.0e9}});
  v.field("zones", zones, {"keep-out zones on the floor: \"circle X Z R\" or \"polygon X1 Z1 X2 Z2 X3 Z3 ...\" (metres)"});
  v.group("long_take", long_take, "lengths beyond one window: overlapping windows, each inpainted from the last");
  v.field("text", text, {"the prompt"});
  v.field("length", length, {"frames to generate (30 fps)", Range{1, 5000}});
  v.field("num_samples", num_samples, {"samples per prompt", Range{1, 1024}});
  v.field("followers", followers, {"followers of the one leader (> 1: K pairs in one batch sharing the leader; "
                                   "num_samples 1)", Range{1, 16}});
  v.field("seed", seed, {"seed of the initial noise", Range{0, 9.0e15}});
  v.field("noise", noise, {"optional NPY with the initial noise x_T (N, T, 524); overrides seed"});
  v.field("device", device, {"cpu, cuda or cuda:N"});
  v.field("threads", threads,
          {"CPU threads for the matrix products (0 = the machine's cores); the other thread pool gets 1 "
           "(docs/benchmarks.md \"The CPU's two thread pools and its allocator\")",
           Range{0, 1024}});
}

void LongTakeConfig::visit_fields(FieldVisitor& v) {
  v.field("window", window, {"frames per window (at most model.max_len); a longer length is generated in windows",
                             Range{2, 5000}});
  v.field("overlap", overlap, {"frames each window shares with the previous one", Range{0, 4999}});
  v.field("inpaint", inpaint, {"condition each window's overlap on the previous window (false: independent windows, "
                               "joined end to start)"});
  v.field("ramp_exponent", ramp_exponent, {"inpainting weight per step over the overlap: 1 - (1 - r)^(1/e) for the "
                                           "linear ramp r from 1 to 1/overlap; the weight compounds over the sampling "
                                           "steps, and e > 1 keeps the known frames from holding the whole overlap "
                                           "(1 = r; 0 = auto: max(1, steps / 25), e.g. 2 for DDIM-50)", Range{0, 100}});
}

void LongTakeConfig::validate() const {
  LF_CHECK(overlap < window, "long_take.overlap: got {}, expected fewer than long_take.window = {} frames", overlap,
           window);
  LF_CHECK(ramp_exponent == 0 || ramp_exponent >= 1,
           "long_take.ramp_exponent: got {}, expected 0 (auto) or a number >= 1", ramp_exponent);
}

void GenerateConfig::validate() const {
  LF_CHECK(length <= model.max_len || long_take.window <= model.max_len,
           "length: got {}, expected at most model.max_len = {} (or long_take.window <= it)", length, model.max_len);
  LF_CHECK(length <= long_take.window || long_take.window <= model.max_len,
           "long_take.window: got {}, expected at most model.max_len = {}", long_take.window, model.max_len);
  LF_CHECK(followers == 1 || (num_samples == 1 && length <= long_take.window && noise.empty() &&
                               guidance.pace.leader != "both"),
           "followers: got {}, which needs num_samples 1, no long take, no noise file and one leader", followers);
  LF_CHECK(length <= long_take.window || noise.empty(), "noise: a long take (length {} > long_take.window {}) draws "
           "its noise per window from the seed; remove noise", length, long_take.window);
  LF_CHECK(model.input_dim == motion::kFeatDim, "model.input_dim: got {}, expected {} (InterGen's feature layout)",
           model.input_dim, motion::kFeatDim);
  if (!trajectory.empty()) {
    for (const auto& f : trajectory) LF_CHECK(!f.empty(), "trajectory: got an empty file name");
    const size_t want = guidance.pace.leader == "both" ? 2 : 1;
    LF_CHECK(trajectory.size() == want, "trajectory: got {} file(s) for guidance.pace.leader \"{}\", expected {}",
             trajectory.size(), guidance.pace.leader, want);
  }
  for (size_t i = 0; i < zones.size(); ++i) guidance::parse_zone(zones[i], fmt::format("zones[{}]", i));
}

io::Json versions_json() {
  io::Json v = io::Json::object();
  v.set("lf", version_string());
  v.set("libtorch", TORCH_VERSION);
  v.set("git_commit", git_commit());
  v.set("cuda_available", torch::cuda::is_available());
  return v;
}

GenerationSession::GenerationSession(const GenerateConfig& cfg) : cfg_(cfg) {
  validate_all(cfg_);
  // The products run in bf16 on the OpenMP pool in fast mode, in fp32 on OpenBLAS's otherwise.
  set_cpu_threads(cfg_.threads, cfg_.inference.precision == "fast" ? ProductPool::kIntraOp : ProductPool::kBlas);
  torch::Device device = parse_device(cfg_.device, "device");
  Timer timer;
  pipe_ = std::make_unique<InterGenPipeline>(cfg_.model, cfg_.assets.checkpoint, device);
  for (const auto& n : pipe_->set_inference(cfg_.inference).notes) notes_.push_back(n);
  // A self-contained checkpoint (lf train tokenizer: words) brings its vocabulary and statistics;
  // the asset files are then not opened (an explicitly set path is reported as ignored).
  const AssetsConfig defaults;
  if (pipe_->has_embedded_vocab()) {
    if (cfg_.assets.vocab != defaults.vocab)
      notes_.push_back(fmt::format("assets.vocab '{}' ignored: the checkpoint carries its own word vocabulary",
                                   cfg_.assets.vocab));
  } else {
    pipe_->set_tokenizer(cfg_.assets.vocab);
  }
  if (pipe_->has_embedded_stats()) {
    for (const auto& [key, value, def] : {std::make_tuple("mean", cfg_.assets.mean, defaults.mean),
                                          std::make_tuple("std", cfg_.assets.std, defaults.std)})
      if (value != def)
        notes_.push_back(fmt::format("assets.{} '{}' ignored: the checkpoint carries its own normalisation statistics",
                                     key, value));
    norm_ = std::make_unique<motion::Normalizer>(pipe_->embedded_normalizer());
  } else {
    norm_ = std::make_unique<motion::Normalizer>(motion::Normalizer::from_files(cfg_.assets.mean, cfg_.assets.std));
  }
  seconds_load_ = timer.seconds();
}

GenerationSession::~GenerationSession() = default;

std::vector<LeaderTarget> GenerationSession::read_targets(int64_t length, std::vector<std::string>* notes) const {
  std::vector<LeaderTarget> targets;
  if (cfg_.trajectory.empty()) return targets;
  const auto leaders = guidance::leader_persons(cfg_.guidance.pace.leader);
  for (size_t i = 0; i < leaders.size(); ++i)
    targets.push_back({leaders[i], guidance::read_trajectory(cfg_.trajectory.at(i), length, guidance::kDefaultFps,
                                                             leaders[i], notes)});
  return targets;
}

guidance::Constraints GenerationSession::read_constraints(int64_t length, const std::vector<LeaderTarget>& targets) const {
  guidance::Constraints c;
  if (!cfg_.plan.empty()) c = guidance::read_plan(cfg_.plan, cfg_.plan_index).constraints;
  for (size_t i = 0; i < cfg_.zones.size(); ++i)
    c.zones.push_back(guidance::parse_zone(cfg_.zones[i], fmt::format("zones[{}]", i)));
  // Zones a trajectory file names ("# zone: ..." lines, JSON "zones"), in the same frame.
  for (const auto& target : targets)
    for (const auto& z : target.trajectory.zones) c.zones.push_back(guidance::parse_zone(z, "trajectory zone"));
  guidance::check_constraints(c, length, cfg_.plan.empty() ? "zones" : cfg_.plan);
  return c;
}

namespace {
/// Initial noise must be finite: NaN/Inf would run the whole sampler to a diverged sample.
/// `what` names the input (the NPY file, or "initial noise x_T" for the C++ API).
void check_finite_noise(const torch::Tensor& x_T, const std::string& what) {
  auto bad = torch::logical_not(torch::isfinite(x_T)).flatten();
  if (!bad.any().item<bool>()) return;
  const int64_t i = bad.nonzero()[0][0].item<int64_t>();
  const int64_t F = x_T.size(-1), T = x_T.size(-2);
  throw Error(fmt::format("{}: value {} at [{}, {}, {}]; expected finite numbers (N(0, 1) noise)", what,
                          x_T.flatten()[i].item<double>(), i / (T * F), (i / F) % T, i % F));
}
}  // namespace

GenerateResult GenerationSession::run(const std::vector<std::string>& texts, const torch::Tensor& x_T,
                                      const std::vector<LeaderTarget>& targets, uint64_t seed,
                                      const ProgressFn& progress, const RunExtras& extras) {
  const auto& constraints = extras.constraints;
  const int64_t n = static_cast<int64_t>(texts.size());
  LF_CHECK(n >= 1 && x_T.dim() == 3 && x_T.size(0) == n && x_T.size(2) == 2 * motion::kFeatDim,
           "generate: initial noise: got {}, expected ({}, T, {})", detail::shape_str(x_T.sizes().vec()), n,
           2 * motion::kFeatDim);
  const int64_t length = x_T.size(1);
  LF_CHECK(length >= 1 && length <= cfg_.model.max_len, "generate: length: got {}, expected 1..{}", length,
           cfg_.model.max_len);
  check_finite_noise(x_T, "generate: initial noise x_T");
  guidance::check_constraints(constraints, length, "generate: constraints");
  for (const auto& t : targets)
    guidance::check_target(t.trajectory, length, guidance::kDefaultFps,
                           fmt::format("generate: the target of person {}", t.person + 1));
  GenerateResult r;
  r.seconds_load = seconds_load_;
  r.targets = targets;
  r.device = pipe_->device().str();
  r.inference = model::describe(pipe_->inference());
  r.notes = notes_;
  std::vector<std::string> unknown;
  std::string listed;
  for (const auto& t : texts)
    for (const auto& w : pipe_->unknown_words(t))
      if (std::find(unknown.begin(), unknown.end(), w) == unknown.end()) {
        listed += (unknown.empty() ? "" : ", ") + w;
        unknown.push_back(w);
      }
  if (!text::have_unicode_tables())
    for (const auto& t : texts)
      if (std::any_of(t.begin(), t.end(), [](char c) { return static_cast<unsigned char>(c) >= 0x80; })) {
        r.notes.push_back("text: this build has no Unicode tables (built without utf8proc): the prompt's non-ASCII "
                          "characters are classified as ASCII-only, so its tokens can differ from the reference's");
        break;
      }
  if (!unknown.empty())
    r.notes.push_back(fmt::format("text: {} word(s) outside the checkpoint's vocabulary read as unknown: {}",
                                  unknown.size(), listed));
  for (const auto& t : std::set<std::string>(texts.begin(), texts.end())) {
    const int64_t n_tok = pipe_->token_count(t), cap = pipe_->token_capacity();
    if (n_tok > cap)  // clip.tokenize(truncate=True) keeps the first tokens, as the reference does
      r.notes.push_back(fmt::format("text: the prompt has {} tokens; the text encoder reads the first {} and ignores "
                                    "the last {} (shorten the prompt to keep them)", n_tok, cap, n_tok - cap));
    if (n_tok == 0)
      r.notes.push_back("text: the prompt is empty: the motion is conditioned on the empty text (close to unconditional)");
  }
  Timer timer;
  auto cond = pipe_->encode_texts(texts);  // (N, W)
  r.seconds_text = timer.seconds();

  diffusion::SampleOptions opt;
  const auto sched = diffusion::sampling_schedule(cfg_.diffusion);
  std::unique_ptr<guidance::GuidanceChain> chain;
  if (guidance::chain_acts(cfg_.guidance, !targets.empty(), !constraints.empty())) {
    std::vector<guidance::Trajectory> per_sample;
    for (int64_t k = 0; k < n; ++k)
      for (const auto& t : targets) per_sample.push_back(t.trajectory);
    guidance::GuidanceConfig gc = cfg_.guidance;
    if (targets.size() > 1 && gc.adapter.enabled) {
      gc.adapter.enabled = false;
      r.notes.push_back("guidance.adapter skipped: leader \"both\" leaves no follower");
    }
    chain = std::make_unique<guidance::GuidanceChain>(gc, per_sample, n, *norm_, sched.timestep_map,
                                                      cfg_.diffusion.diffusion_steps, seed + 1, constraints);
    if (chain->steer_weight_unused())
      r.notes.push_back("guidance.adapter.steer_weight ignored: nothing steers x_t (the Pace Controller needs a "
                        "trajectory and guidance.pace.steer_iters > 0; the feet term guidance.feet.enabled)");
    opt.hooks.push_back(chain.get());
  }
  for (auto* h : extras.hooks) opt.hooks.push_back(h);
  Timer step_timer;
  const int64_t total = static_cast<int64_t>(sched.timestep_map.size());
  opt.on_step = [&](const diffusion::StepState& s) {
    r.steps.push_back({s.iteration, s.t, step_timer.seconds()});
    step_timer.reset();
    if (progress) progress(s.iteration + 1, total);
    return true;
  };
  auto gen = make_generator(seed);
  timer.reset();
  auto res = pipe_->sample(cond, x_T.to(pipe_->device()), cfg_.diffusion, opt, &gen);
  r.seconds_sample = timer.seconds();

  r.motion_normalised = res.x0.to(torch::kCPU);                                                // (N, T, 524)
  r.motion = norm_->denormalize(r.motion_normalised.view({n, length, 2, motion::kFeatDim}));  // (N, T, 2, 262)
  r.joints = motion::positions(r.motion).permute({0, 2, 1, 3, 4}).contiguous();              // (N, 2, T, 22, 3)
  if (!torch::isfinite(r.joints).all().item<bool>() || r.joints.abs().max().item<double>() > kDivergedM)
    r.notes.push_back(fmt::format(
        "the sample diverged (joint coordinates non-finite or beyond {} m){}", kDivergedM,
        chain ? ": the guidance's edits fed back through the network; per-frame offsets in the velocity channels do "
                "this (guidance.pace.smooth_sigma 0, or a random-weight model) - try smooth_sigma > 0 or "
                "edit_velocity: final"
              : ""));
  if (chain) r.guidance_steps = chain->stats();
  r.metrics = generation_metrics(r.joints, r.targets, cfg_.guidance.adapter.capsules);
  if (!constraints.empty()) {
    r.metrics.set("constraints", constraint_metrics(r.joints, constraints));
    if (r.metrics.contains("per_sample")) {  // each sample's own, for lf ablate's replications
      io::Json per = io::Json::array();
      for (int64_t k = 0; k < n; ++k) {
        io::Json one = r.metrics.at("per_sample")[static_cast<size_t>(k)];
        one.set("constraints", constraint_metrics(r.joints.slice(0, k, k + 1), constraints));
        per.push_back(one);
      }
      r.metrics.set("per_sample", per);
    }
  }
  if (chain) r.metrics.set("guidance", guidance_stats_json(r.guidance_steps));
  return r;
}

GenerateResult generate(GenerateConfig& cfg, const ProgressFn& progress) {
  GenerationSession session(cfg);
  const int64_t n = cfg.num_samples, f = 2 * motion::kFeatDim;
  std::vector<std::string> read_notes;
  auto targets = session.read_targets(cfg.length, &read_notes);
  RunExtras extras;
  extras.constraints = session.read_constraints(cfg.length, targets);
  GenerateResult r;
  if (cfg.length > cfg.long_take.window) {
    r = generate_long_take(session, cfg.text, targets, extras.constraints, progress);
  } else if (cfg.followers > 1) {
    r = generate_followers(session, targets, extras, progress);
  } else {
    torch::Tensor x_T;
    if (!cfg.noise.empty()) {
      x_T = io::read_npy(cfg.noise, {n, cfg.length, f}).to(torch::kFloat32);
      check_finite_noise(x_T, cfg.noise);
    } else {
      auto gen = make_generator(static_cast<uint64_t>(cfg.seed));
      x_T = lf::randn({n, cfg.length, f}, gen);
    }
    std::vector<std::string> texts(static_cast<size_t>(n), cfg.text);
    r = session.run(texts, x_T, targets, static_cast<uint64_t>(cfg.seed), progress, extras);
  }
  r.notes.insert(r.notes.begin(), read_notes.begin(), read_notes.end());
  return r;
}

namespace {

void write_one(const fs::path& dir, const GenerateResult& r, int64_t k) {
  io::write_npy((dir / "motion.npy").string(), r.motion[k]);  // (T, 2, 262)
  io::write_npy((dir / "joints.npy").string(), r.joints[k]);  // (2, T, 22, 3)
}

}  // namespace

void write_generation(const std::string& out_dir, GenerateConfig& cfg, const GenerateResult& r,
                      const io::Json& extra_report) {
  fs::path out(out_dir);
  fs::path stage = out.string() + ".partial-" + std::to_string(::getpid());
  std::error_code ec;
  fs::remove_all(stage, ec);
  try {
    fs::create_directories(stage);
    const int64_t n = r.group_joints.defined() ? 1 : r.motion.size(0);
    if (r.group_joints.defined()) {  // one leader and its followers, the leader first
      io::write_npy((stage / "motion.npy").string(), r.group_motion);  // (T, K+1, 262)
      io::write_npy((stage / "joints.npy").string(), r.group_joints);  // (K+1, T, 22, 3)
    } else if (n == 1) {
      write_one(stage, r, 0);
    } else {
      for (int64_t k = 0; k < n; ++k) {
        fs::path d = stage / fmt::format("sample_{}", k);
        fs::create_directories(d);
        write_one(d, r, k);
      }
    }
    io::Json report = io::Json::object();
    report.set("command", "generate");
    report.set("text", cfg.text);
    report.set("seed", cfg.seed);
    report.set("frames", r.motion.size(1));
    report.set("num_samples", n);
    io::Json timings = io::Json::object();
    timings.set("load_s", r.seconds_load);
    timings.set("text_s", r.seconds_text);
    timings.set("sample_s", r.seconds_sample);
    timings.set("steps", static_cast<int64_t>(r.steps.size()));
    report.set("timings", timings);
    for (const auto& t : r.targets)
      guidance::write_trajectory_csv((stage / fmt::format("trajectory_{}.csv", t.person + 1)).string(), t.trajectory);
    report.set("guided", !r.targets.empty());
    if (!r.notes.empty()) report.set("notes", io::Json::array_of(r.notes));
    if (!r.metrics.is_null()) report.set("metrics", r.metrics);
    report.set("versions", versions_json());
    report.set("device", r.device);
    const auto threads = cpu_threads();
    report.set("threads", static_cast<int64_t>(threads.intra_op));
    report.set("blas_threads", static_cast<int64_t>(threads.blas));
    report.set("inference", r.inference);
    report.set("config", config_to_json(cfg));
    for (const auto& kv : extra_report.is_object() ? extra_report.as_object() : io::Json::Object{})
      report.set(kv.first, kv.second);
    io::write_json((stage / "report.json").string(), report);
    io::save_config((stage / "config.yaml").string(), cfg);
    // Move every staged entry into place.
    fs::create_directories(out);
    for (const auto& e : fs::directory_iterator(stage)) {
      fs::path dst = out / e.path().filename();
      fs::remove_all(dst, ec);
      fs::rename(e.path(), dst);
    }
    fs::remove_all(stage, ec);
  } catch (const fs::filesystem_error& e) {
    fs::remove_all(stage, ec);
    throw Error(fmt::format("{}: cannot write the output folder: {}", out_dir, e.what()));
  } catch (...) {
    fs::remove_all(stage, ec);
    throw;
  }
}

}  // namespace lf::experiment
