// lf/experiment/heldout.cpp — text-only samples vs the held-out clips (see heldout.h).
#include "lf/experiment/heldout.h"

#include <algorithm>
#include <map>

#include "lf/core/error.h"
#include "lf/core/random.h"
#include "lf/data/interhuman.h"
#include "lf/eval/control_metrics.h"
#include "lf/io/atomic_file.h"
#include "lf/io/yaml_config.h"
#include "lf/motion/bone_lengths.h"
#include "lf/motion/features.h"
#include "lf/motion/skeleton.h"

namespace lf::experiment {
namespace {

io::Json quality_json(const MotionQuality& q) {
  auto j = io::Json::object();
  j.set("foot_skating_ratio", io::Json(q.foot_skating_ratio));
  j.set("bone_length_std_m", io::Json(q.bone_length_std_m));
  j.set("floor_height_m", io::Json(q.floor_height_m));
  j.set("floating_ratio", io::Json(q.floating_ratio));
  j.set("penetration_ratio", io::Json(q.penetration_ratio));
  j.set("root_speed_mps", io::Json(q.root_speed_mps));
  j.set("frames", io::Json(q.frames));
  return j;
}

struct Acc {
  double skate = 0, bone = 0, floor = 0, floating = 0, pen = 0, speed = 0;
  int64_t n = 0, overlapping = 0;
  void add(const MotionQuality& q) {
    skate += q.foot_skating_ratio;
    bone += q.bone_length_std_m;
    floor += q.floor_height_m;
    floating += q.floating_ratio;
    pen += q.penetration_ratio;
    speed += q.root_speed_mps;
    overlapping += q.penetration_ratio > 0;
    ++n;
  }
  io::Json json() const {
    auto j = io::Json::object();
    const double d = n > 0 ? static_cast<double>(n) : 1.0;
    j.set("samples", io::Json(n));
    j.set("foot_skating_ratio", io::Json(skate / d));
    j.set("bone_length_std_m", io::Json(bone / d));
    j.set("floor_height_m", io::Json(floor / d));
    j.set("floating_ratio", io::Json(floating / d));
    j.set("penetration_ratio", io::Json(pen / d));
    j.set("samples_with_overlap", io::Json(overlapping));
    j.set("root_speed_mps", io::Json(speed / d));
    return j;
  }
};

/// Pair joints (2, T, 22, 3) of a dataset item's canonical features (T, 262) x 2.
torch::Tensor pair_joints(const torch::Tensor& m1, const torch::Tensor& m2, int64_t T) {
  return torch::stack({motion::positions(m1.slice(0, 0, T)), motion::positions(m2.slice(0, 0, T))});
}

}  // namespace

void HeldoutConfig::visit_fields(FieldVisitor& v) {
  v.field("base", base, {"lf generate YAML of the model and sampler (its text, length and trajectory are not used)"});
  v.field("set", set, {"overrides \"key=value\" applied to the base"});
  v.field("data_root", data_root, {"an lf dataset folder (lf dataset --out)"});
  v.field("split", split, {"split whose items are compared", {}, {"train", "val", "test"}});
  v.field("max_items", max_items, {"compare the split's first N ids (0 = all)", Range{0, {}}});
  v.field("samples", samples, {"generated samples per item", Range{1, 1000}});
  v.field("max_frames", max_frames, {"frames compared per item (its first min(length, max_frames))", Range{2, 100000}});
}

void HeldoutConfig::validate() const {
  LF_CHECK(!base.empty(), "base: got nothing, expected the path of an lf generate config");
  LF_CHECK(!data_root.empty(), "data_root: an lf dataset folder is required (lf dataset --out DIR)");
  LF_CHECK(split == "train" || split == "val" || split == "test", "split: got \"{}\", expected train, val or test",
           split);
}

MotionQuality motion_quality(const torch::Tensor& joints, const motion::CapsuleConfig& capsules) {
  LF_CHECK(joints.dim() == 4 && joints.size(0) == 2 && joints.size(2) == motion::kNumJoints && joints.size(3) == 3,
           "motion_quality: joints: got {}, expected (2, T, 22, 3)", detail::shape_str(joints.sizes().vec()));
  const auto j = joints.to(torch::kCPU, torch::kFloat64);
  MotionQuality q;
  q.frames = j.size(1);
  for (int64_t p = 0; p < 2; ++p) {
    q.foot_skating_ratio += eval::foot_skating_ratio(j[p]) / 2;
    q.bone_length_std_m += eval::bone_length_std(j[p]) / 2;
    auto lowest = motion::lowest_foot_height(j[p]);                                 // (T)
    q.floor_height_m += lowest.median().item<double>() / 2;
    q.floating_ratio += (lowest > kFloatingHeightM).to(torch::kFloat64).mean().item<double>() / 2;
    if (q.frames > 1) {
      auto root_xz = j[p].select(1, motion::kRootJoint).index_select(1, torch::tensor({0, 2}));  // (T, 2)
      const double path_m = (root_xz.slice(0, 1) - root_xz.slice(0, 0, -1)).norm(2, 1).sum().item<double>();
      q.root_speed_mps += path_m / (static_cast<double>(q.frames - 1) / eval::kDefaultFps) / 2;
    }
  }
  q.penetration_ratio = motion::summarize(motion::penetration(j[0], j[1], capsules)).penetrating_ratio;
  return q;
}

HeldoutResult run_heldout(const HeldoutConfig& cfg_in, const HeldoutProgress& progress) {
  auto cfg = cfg_in;
  validate_all(cfg);
  const auto manifest_path = cfg.data_root + "/manifest.json";
  const auto manifest = io::parse_json(io::read_file(manifest_path), manifest_path);
  std::map<std::string, io::Json> by_id;
  for (const auto& it : manifest.at("items").as_array()) by_id[it.at("id").as_string()] = it;
  data::InterHumanConfig ih;
  ih.data_root = cfg.data_root;
  ih.split = cfg.split;
  ih.mirror = false;
  ih.swap_before = ih.swap_after = false;
  ih.min_length = 2;
  ih.max_length = 100000;  // whole clips: no random crop
  data::InterHumanDataset ds(ih);
  int64_t n = ds.size();
  if (cfg.max_items > 0) n = std::min(n, cfg.max_items);
  LF_CHECK(n > 0, "{}: split '{}' has no items", cfg.data_root, cfg.split);
  GenerateConfig gcfg;
  io::load_config(cfg.base, gcfg);
  io::apply_overrides(gcfg, cfg.set);
  GenerationSession session(gcfg);
  const auto& caps = gcfg.guidance.adapter.capsules;
  HeldoutResult res;
  auto items = io::Json::array();
  std::map<std::string, Acc> gt, gen;
  auto gen_rng = make_generator(0);
  for (int64_t i = 0; i < n; ++i) {
    const auto& e = ds.entry(i);
    auto item = ds.get(i, gen_rng);
    const int64_t T = std::min(item.length, cfg.max_frames);
    LF_CHECK(T >= 2, "{}: item {} has {} frames, expected >= 2", cfg.data_root, e.id, T);
    const auto it = by_id.find(e.id);
    LF_CHECK(it != by_id.end(), "{}: item {} is not in manifest.json", manifest_path, e.id);
    const bool contact = it->second.at("contact").as_bool();
    const std::string group = contact ? "contact" : "no_contact";
    const auto qg = motion_quality(pair_joints(item.motion1, item.motion2, T), caps);
    gt["all"].add(qg);
    gt[group].add(qg);
    const std::vector<std::string> texts(static_cast<size_t>(cfg.samples), e.texts.front());
    const uint64_t seed = static_cast<uint64_t>(gcfg.seed) + static_cast<uint64_t>(i) * 1000;
    auto g = make_generator(seed);
    auto x_T = lf::randn({cfg.samples, T, 2 * motion::kFeatDim}, g);
    auto r = session.run(texts, x_T, {}, seed);
    for (const auto& note : r.notes)
      if (std::find(res.notes.begin(), res.notes.end(), note) == res.notes.end()) res.notes.push_back(note);
    auto samples = io::Json::array();
    for (int64_t k = 0; k < cfg.samples; ++k) {
      const auto q = motion_quality(r.joints[k], caps);  // (2, T, 22, 3)
      gen["all"].add(q);
      gen[group].add(q);
      samples.push_back(quality_json(q));
    }
    auto rec = io::Json::object();
    rec.set("id", io::Json(e.id));
    rec.set("text", io::Json(e.texts.front()));
    rec.set("source", it->second.at("source"));
    rec.set("contact", io::Json(contact));
    rec.set("gt", quality_json(qg));
    rec.set("generated", samples);
    items.push_back(rec);
    if (progress) progress(i + 1, n);
  }
  auto summary = io::Json::object();
  res.table_md = fmt::format("| items ({} split, {} sample(s) each) | | foot skating ratio | bone-length std (cm) | "
                             "floor height (cm) | floating frames | penetration frames | samples with overlap | root speed (m/s) |\n"
                             "|---|---|---|---|---|---|---|---|---|\n", cfg.split, cfg.samples);
  for (const char* g : {"all", "no_contact", "contact"}) {
    if (!gt.count(g)) continue;
    auto s = io::Json::object();
    s.set("gt", gt[g].json());
    s.set("generated", gen[g].json());
    summary.set(g, s);
    for (const auto& [who, a] : {std::pair<const char*, const Acc*>{"ground truth", &gt[g]}, {"generated", &gen[g]}}) {
      const double d = static_cast<double>(std::max<int64_t>(a->n, 1));
      res.table_md += fmt::format("| {} ({}) | {} | {:.3f} | {:.2f} | {:.1f} | {:.3f} | {:.3f} | {} / {} | {:.2f} |\n",
                                  g, gt[g].n, who, a->skate / d, 100 * a->bone / d, 100 * a->floor / d,
                                  a->floating / d, a->pen / d, a->overlapping, a->n, a->speed / d);
    }
  }
  res.report = io::Json::object();
  res.report.set("data_root", io::Json(cfg.data_root));
  res.report.set("split", io::Json(cfg.split));
  res.report.set("summary", summary);
  res.report.set("items", items);
  res.report.set("notes", io::Json::array_of(res.notes));
  return res;
}

}  // namespace lf::experiment
