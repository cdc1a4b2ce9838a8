// lf/experiment/evaluate.cpp — the InterGen evaluation protocol over methods and replications.
#include "lf/experiment/evaluate.h"

#include <fmt/format.h>

#include <filesystem>
#include <set>

#include "lf/core/error.h"
#include "lf/core/interrupt.h"
#include "lf/core/random.h"
#include "lf/core/shapes.h"
#include "lf/core/timer.h"
#include "lf/dist/group.h"
#include "lf/eval/metrics.h"
#include "lf/guidance/pace_controller.h"
#include "lf/io/atomic_file.h"
#include "lf/io/checkpoint.h"
#include "lf/io/npy.h"
#include "lf/io/yaml_config.h"
#include "lf/motion/features.h"
#include "lf/text/tokenizer.h"

namespace fs = std::filesystem;

namespace lf::experiment {

void EvalProtocolConfig::visit_fields(FieldVisitor& v) {
  v.field("methods", methods, {"rows of the table: ground_truth, text_only, guided"});
  v.field("replications", replications, {"replications of the whole protocol (reference: 20)", Range{1, 1000}});
  v.field("batch_size", batch_size, {"evaluation batch for R-precision / MM Dist (reference: 96)", Range{2, 100000}});
  v.field("mm_samples", mm_samples, {"items generated mm_repeats times for MultiModality (0 = skip)", Range{0, 100000}});
  v.field("mm_repeats", mm_repeats, {"generations per MultiModality item", Range{2, 1000}});
  v.field("mm_times", mm_times, {"MultiModality pairs drawn", Range{1, 1000}});
  v.field("diversity_times", diversity_times, {"Diversity pairs drawn", Range{1, 100000}});
  v.field("max_items", max_items, {"use the first N items of the split only (0 = all)", Range{0, 1e9}});
  v.field("include_height", include_height, {"guided: constrain the root's height as well as x, z"});
  v.field("seed", seed, {"seed of every random choice (crops, person order, noise, draws)", Range{0, 9.0e15}});
}

void EvalProtocolConfig::validate() const {
  static const std::set<std::string> known = {"ground_truth", "text_only", "guided"};
  LF_CHECK(!methods.empty(), "protocol.methods: got an empty list, expected some of ground_truth, text_only, guided");
  std::set<std::string> seen;
  for (const auto& m : methods) {
    LF_CHECK(known.count(m), "protocol.methods: got '{}', expected ground_truth, text_only or guided", m);
    LF_CHECK(seen.insert(m).second, "protocol.methods: '{}' appears twice", m);
  }
  LF_CHECK(mm_samples == 0 || mm_repeats > mm_times,
           "protocol.mm_times: got {}, expected fewer than mm_repeats = {} (pairs are drawn without replacement)",
           mm_times, mm_repeats);
}

EvalConfig::EvalConfig() {
  data.split = "test";
  data.mirror = false;
}

void EvalConfig::visit_fields(FieldVisitor& v) {
  v.group("generate", generate, "the generator: model, diffusion, guidance, assets, device (lf generate's keys)");
  v.group("data", data, "the InterHuman split evaluated");
  v.group("evaluator", evaluator, "InterCLIP sizes (configs/eval_model.yaml)");
  v.field("evaluator_checkpoint", evaluator_checkpoint, {"converted InterCLIP weights (scripts/convert_intergen.py)"});
  v.group("protocol", protocol, "replications, batch size and the metrics' draws");
}

void EvalConfig::validate() const {
  LF_CHECK(!evaluator_checkpoint.empty(), "evaluator_checkpoint: got nothing, expected the converted InterCLIP file");
  LF_CHECK(generate.trajectory.empty(),
           "generate.trajectory: got {} file(s), expected none (lf eval takes each item's ground-truth path)",
           generate.trajectory.size());
}

const std::vector<std::string>& eval_metric_names() {
  static const std::vector<std::string> names = {
      "r_precision_top1", "r_precision_top2", "r_precision_top3", "fid",           "mm_dist",
      "diversity",        "multimodality",    "avg_err_m",        "traj_err_20cm", "loc_err_20cm",
      "traj_err_50cm",    "loc_err_50cm",     "penetration_ratio", "max_penetration_m", "foot_skating_ratio",
      "bone_length_std_m", "sample_s"};
  return names;
}

namespace {

using lf::motion::kPersons;

struct Items {
  torch::Tensor motions;  // (N, L, 524) raw features, zero padded
  torch::Tensor lens;     // (N) int64
  std::vector<std::string> texts, names;
};

Items draw_items(const data::InterHumanDataset& ds, int64_t n, torch::Generator& gen) {
  std::vector<data::InterHumanItem> items;
  for (int64_t i = 0; i < n; ++i) items.push_back(ds.get(i, gen));
  auto b = data::collate(items);
  return {b.motions, b.lengths, b.texts, b.names};
}

/// Embeds (motions, texts) in shuffled batches of `bs` (drop_last), like the reference loaders;
/// InterCLIP returns each batch's rows sorted by length. With several ranks each rank embeds the
/// rows it owns (items [lo, hi)) in its own batches, un-sorts them, and every rank assembles all
/// rows in the one-process order: shuffled positions, each batch of bs sorted by length (a row's
/// embedding does not depend on the other rows of its batch).
struct Embedded {
  torch::Tensor text, motion;  // (M, 512) in batch order, M = floor(N / bs) * bs
};
Embedded embed(eval::InterCLIP& clip, const text::ClipTokenizer& tok, const torch::Tensor& motions,
               const torch::Tensor& lens, const std::vector<std::string>& texts, int64_t bs, torch::Generator& gen,
               bool with_text, dist::Group& group, int64_t lo, int64_t hi) {
  const int64_t n = motions.size(0), used = (n / bs) * bs;
  auto perm = torch::randperm(n, gen, torch::kInt64);
  const bool sharded = group.size() > 1;
  std::vector<int64_t> mine;  // positions in the shuffled order whose item this rank embeds
  for (int64_t p = 0; p < used; ++p) {
    const int64_t i = perm[p].item<int64_t>();
    if (!sharded || (i >= lo && i < hi)) mine.push_back(p);
  }
  const auto dev = clip->latent_scale.device();
  const int64_t width = clip->config().emb_dim;
  std::vector<torch::Tensor> te, me;
  torch::NoGradGuard ng;
  for (size_t s = 0; s < mine.size(); s += static_cast<size_t>(bs)) {
    std::vector<int64_t> rows;
    for (size_t k = s; k < std::min(mine.size(), s + static_cast<size_t>(bs)); ++k)
      rows.push_back(perm[mine[k]].item<int64_t>());
    auto idx = torch::tensor(rows, torch::kInt64);
    auto m = motions.index_select(0, idx).to(dev);  // (b, L, 524)
    auto l = lens.index_select(0, idx).to(dev);
    torch::Tensor t_emb, m_emb;  // (b, 512), rows sorted by length
    if (with_text) {
      std::vector<std::string> tx;
      for (int64_t r : rows) tx.push_back(texts[static_cast<size_t>(r)]);
      auto co = clip->co_embeddings(m, l, tok.tokenize(tx, clip->config().clip_context_length).to(dev));
      t_emb = co.text_emb.cpu();
      m_emb = co.motion_emb.cpu();
    } else {
      m_emb = clip->motion_embeddings(m, l).cpu();
    }
    if (sharded) {  // back to this batch's row order
      auto order = eval::length_order(l.cpu());
      m_emb = torch::zeros_like(m_emb).index_copy_(0, order, m_emb);
      if (with_text) t_emb = torch::zeros_like(t_emb).index_copy_(0, order, t_emb);
    }
    me.push_back(m_emb);
    if (with_text) te.push_back(t_emb);
  }
  auto cat = [&](std::vector<torch::Tensor>& parts) {  // (rows of this rank, 512)
    return parts.empty() ? torch::zeros({0, width}) : torch::cat(parts);
  };
  auto lm = cat(me), lt = with_text ? cat(te) : torch::Tensor();
  if (!sharded) return {lt, lm};
  // Every rank's rows at their shuffled positions, then each batch of bs in InterCLIP's length order.
  const auto where = group.all_gather(torch::tensor(mine, torch::kInt64));
  std::vector<torch::Tensor> orders;
  for (int64_t s = 0; s < used; s += bs)
    orders.push_back(eval::length_order(lens.index_select(0, perm.slice(0, s, s + bs))) + s);
  const auto batch_order = torch::cat(orders);  // (used,) position of each output row
  auto place = [&](const torch::Tensor& part) {
    const auto parts = group.all_gather(part);
    auto all = torch::zeros({used, width}, part.options());
    for (size_t r = 0; r < parts.size(); ++r)
      if (parts[r].size(0) > 0) all.index_copy_(0, where[r], parts[r]);
    return all.index_select(0, batch_order);
  };
  return {with_text ? place(lt) : torch::Tensor(), place(lm)};
}

std::vector<LeaderTarget> gt_targets(const torch::Tensor& pair, int64_t len, const std::vector<int64_t>& leaders,
                                     bool include_height) {
  std::vector<LeaderTarget> t;
  for (int64_t p : leaders)
    t.push_back({p, guidance::from_motion(pair.slice(0, 0, len).narrow(-1, p * motion::kFeatDim, motion::kFeatDim),
                                          include_height)});
  return t;
}

void check_same_config(const fs::path& file, const std::string& yaml) {
  if (fs::exists(file)) {
    LF_CHECK(io::read_file(file.string()) == yaml,
             "{}: an evaluation with a different config is cached here; use another --out or delete it", file.string());
  } else {
    io::write_file_atomic(file.string(), yaml);
  }
}

}  // namespace

EvalResult run_evaluation(EvalConfig& cfg, const std::string& out_dir,
                          const std::function<void(const EvalProgress&)>& progress,
                          std::shared_ptr<dist::Group> group_ptr) {
  validate_all(cfg);
  auto group = group_ptr ? group_ptr : dist::Group::single();
  cfg.generate.device = dist::place_device(cfg.generate.device, group->env());
  const auto& pc = cfg.protocol;
  data::InterHumanDataset ds(cfg.data);
  const int64_t n = pc.max_items > 0 ? std::min(pc.max_items, ds.size()) : ds.size();
  LF_CHECK(n >= pc.batch_size, "protocol.batch_size: got {}, but {} has {} usable items in split '{}'; expected "
                               "at most {}", pc.batch_size, cfg.data.data_root, n, cfg.data.split, n);
  LF_CHECK(pc.diversity_times < n, "protocol.diversity_times: got {}, expected fewer than the {} evaluated items",
           pc.diversity_times, n);
  LF_CHECK(pc.mm_samples <= n, "protocol.mm_samples: got {}, expected at most the {} items", pc.mm_samples, n);
  const int64_t used = (n / pc.batch_size) * pc.batch_size;  // embeddings left after drop_last
  LF_CHECK(pc.diversity_times < used, "protocol.diversity_times: got {}, expected fewer than the {} embedded rows "
                                      "(items rounded down to whole batches of {})", pc.diversity_times, used,
           pc.batch_size);
  const torch::Device dev = parse_device(cfg.generate.device, "generate.device");
  eval::InterCLIP clip(cfg.evaluator);
  {
    auto sd = io::load_tensor_archive(cfg.evaluator_checkpoint);
    try {
      io::load_state_dict(*clip, sd, /*strict=*/true);
    } catch (const Error& e) {
      throw Error(fmt::format("{}: evaluator checkpoint does not match the evaluator config: {}",
                              cfg.evaluator_checkpoint, e.what()));
    }
  }
  clip->eval();
  clip->to(dev);
  const auto tok = text::ClipTokenizer::from_file(cfg.generate.assets.vocab);
  bool need_model = false;
  for (const auto& m : pc.methods) need_model = need_model || m != "ground_truth";
  std::unique_ptr<GenerationSession> session;
  if (need_model) session = std::make_unique<GenerationSession>(cfg.generate);
  const auto leaders = guidance::leader_persons(cfg.generate.guidance.pace.leader);

  const fs::path out(out_dir);
  fs::create_directories(out);
  dist::run_collectively(*group, [&] {  // rank 0 owns the folder's config
    if (group->is_main()) check_same_config(out / "eval_config.yaml", io::to_yaml(cfg));
  });

  EvalResult res;
  res.items = n;
  const auto [lo, hi] = dist::shard_range(n, group->rank(), group->size());  // the items this rank generates
  const int64_t F = 2 * motion::kFeatDim;
  for (int64_t r = 0; r < pc.replications; ++r) {
    auto gen = make_generator(mix_seed(static_cast<uint64_t>(pc.seed), static_cast<uint64_t>(r)));
    const Items gt = draw_items(ds, n, gen);     // the GT pass (FID reference)
    const Items base = draw_items(ds, n, gen);   // the items generated for (captions, lengths, paths)
    const auto gt_emb = embed(clip, tok, gt.motions, gt.lens, gt.texts, pc.batch_size, gen, false, *group, lo, hi).motion;
    std::set<int64_t> mm_set;
    torch::Tensor mm_idx;
    if (pc.mm_samples > 0) {
      mm_idx = eval::choice_without_replacement(n, pc.mm_samples, gen);
      for (int64_t k = 0; k < mm_idx.size(0); ++k) mm_set.insert(mm_idx[k].item<int64_t>());
    }
    for (const auto& method : pc.methods) {
      auto& vals = res.values[method];
      torch::Tensor motions = base.motions.clone();                       // (N, L, 524)
      std::map<int64_t, torch::Tensor> mm_motions;                         // item -> (R, T, 524)
      double seconds = 0;
      int64_t timed = 0;
      const fs::path cache = out / "cache" / method / fmt::format("r{}", r);
      if (method != "ground_truth") dist::run_collectively(*group, [&] {
        fs::create_directories(cache);
        for (int64_t i = lo; i < hi; ++i) {
          const int64_t len = base.lens[i].item<int64_t>();
          const int64_t reps = mm_set.count(i) ? pc.mm_repeats : 1;
          const fs::path file = cache / fmt::format("{:05d}_{}.npy", i, base.names[static_cast<size_t>(i)]);
          const std::string time_file = file.string() + ".seconds";  // sampling time per sample
          torch::Tensor m;  // (reps, len, 524) denormalised
          if (fs::exists(file) && fs::exists(time_file)) {
            m = io::read_npy(file.string());
            LF_CHECK(m.dim() == 3 && m.size(0) == reps && m.size(1) == len && m.size(2) == F,
                     "{}: cached generation has shape {}, expected ({}, {}, {}); delete the cache", file.string(),
                     detail::shape_str(m.sizes().vec()), reps, len, F);
            seconds += std::stod(io::read_file(time_file));
            ++timed;
            ++res.cached;
          } else {
            if (stop_requested())  // every finished item is cached (its .seconds file written last)
              throw Interrupted(fmt::format("lf eval: interrupted at {} item {} of {} (replication {}); run the same "
                                            "command again to resume (cached items are reused)",
                                            method, i + 1, n, r + 1));
            const uint64_t s = mix_seed(mix_seed(static_cast<uint64_t>(pc.seed), static_cast<uint64_t>(r)),
                                   static_cast<uint64_t>(i));
            auto g = make_generator(s);
            auto x_T = lf::randn({reps, len, F}, g);
            auto targets = method == "guided" ? gt_targets(base.motions[i], len, leaders, pc.include_height)
                                              : std::vector<LeaderTarget>{};
            std::vector<std::string> texts(static_cast<size_t>(reps), base.texts[static_cast<size_t>(i)]);
            auto g_res = session->run(texts, x_T, targets, s);
            m = g_res.motion.reshape({reps, len, F});
            io::write_npy(file.string(), m);
            const double per = g_res.seconds_sample / static_cast<double>(reps);
            io::write_file_atomic(time_file, fmt::format("{:.17g}\n", per));  // written last: marks the item done
            seconds += per;
            ++timed;
            ++res.generated;
          }
          motions[i].zero_();
          motions[i].slice(0, 0, len).copy_(m[0]);
          if (reps > 1) mm_motions[i] = m;
          if (progress) progress({fmt::format("r{} {}: generate", r + 1, method), i + 1 - lo, hi - lo});
        }
      });
      if (progress) progress({fmt::format("r{} {}: embed", r + 1, method), 0, 1});
      const auto em = embed(clip, tok, motions, base.lens, base.texts, pc.batch_size, gen, true, *group, lo, hi);
      const auto ms = eval::matching_score(em.text, em.motion, pc.batch_size, /*drop_last=*/true);
      for (int64_t k = 0; k < eval::kTopK; ++k)
        vals[fmt::format("r_precision_top{}", k + 1)].push_back(ms.r_precision[static_cast<size_t>(k)]);
      vals["mm_dist"].push_back(ms.mm_dist);
      vals["fid"].push_back(eval::fid(gt_emb, em.motion).fid);
      vals["diversity"].push_back(eval::diversity(em.motion, gen, pc.diversity_times));
      if (method != "ground_truth" && !mm_set.empty()) {
        std::vector<torch::Tensor> per;
        torch::NoGradGuard ng;
        for (const auto& kv : mm_motions) {
          auto m = kv.second.to(dev);
          auto l = torch::full({m.size(0)}, m.size(1), torch::TensorOptions().dtype(torch::kInt64).device(dev));
          per.push_back(clip->encode_motion(m, l).cpu());  // (R, 512)
        }
        // Owners' items in item order: the ranks' contiguous shards, gathered in rank order.
        auto mine = per.empty() ? torch::zeros({0, pc.mm_repeats, cfg.evaluator.emb_dim}) : torch::stack(per);
        vals["multimodality"].push_back(eval::multimodality(torch::cat(group->all_gather(mine)), gen, pc.mm_times));
      }
      // Control and physics metrics per item against its ground-truth leader path, then the mean.
      std::map<std::string, double> sums;
      for (int64_t i = lo; i < hi; ++i) {
        const int64_t len = base.lens[i].item<int64_t>();
        auto pair = motions[i].slice(0, 0, len).view({len, kPersons, motion::kFeatDim});
        auto joints = motion::positions(pair).permute({1, 0, 2, 3});  // (2, len, 22, 3)
        auto m = pair_metrics(joints, gt_targets(base.motions[i], len, leaders, pc.include_height),
                              cfg.generate.guidance.adapter.capsules);
        for (const auto& kv : m.as_object()) {
          if (kv.second.is_number()) sums[kv.first] += kv.second.as_number();
          if (kv.second.is_array() && !kv.second.as_array().empty() && kv.second[0].is_number())
            sums[kv.first] += 0.5 * (kv.second[0].as_number() + kv.second[1].as_number());
        }
      }
      // Summed over the ranks: every metric's sum and whether it exists, the sampling time.
      std::vector<double> totals;
      for (const auto& name : eval_metric_names()) {
        totals.push_back(sums.count(name) ? sums[name] : 0.0);
        totals.push_back(sums.count(name) ? 1.0 : 0.0);
      }
      totals.push_back(seconds);
      totals.push_back(static_cast<double>(timed));
      totals = group->all_reduce_sum(totals);
      const auto& names = eval_metric_names();
      for (size_t k = 0; k < names.size(); ++k)
        if (totals[2 * k + 1] > 0) vals[names[k]].push_back(totals[2 * k] / static_cast<double>(n));
      seconds = totals[totals.size() - 2];
      timed = static_cast<int64_t>(totals.back());
      if (timed > 0) vals["sample_s"].push_back(seconds / static_cast<double>(timed));
    }
  }
  const auto counts = group->all_reduce_sum({static_cast<double>(res.cached), static_cast<double>(res.generated)});
  res.cached = static_cast<int64_t>(counts[0]);
  res.generated = static_cast<int64_t>(counts[1]);
  if (group->is_main()) write_eval_report(cfg, res, out_dir);  // only rank 0 writes the tables
  return res;
}

}  // namespace lf::experiment
