// lf/data/mocap_set_write.cpp — build_mocap_set: every source turned into items, written in
// InterHuman's layout under a temporary folder that is renamed when complete (see mocap_set.h).
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "lf/core/constants.h"
#include "lf/core/error.h"
#include "lf/core/strings.h"
#include "lf/data/bvh_to_smpl.h"
#include "lf/data/cleanup.h"
#include "lf/data/interhuman.h"
#include "lf/data/mocap_set_detail.h"
#include "lf/data/sbu.h"
#include "lf/io/atomic_file.h"
#include "lf/io/bvh.h"
#include "lf/io/npy.h"
#include "lf/io/yaml_config.h"
#include "lf/motion/preprocess.h"
#include "lf/motion/skeleton.h"

namespace fs = std::filesystem;

namespace lf::data {
namespace {

constexpr double kCm = 100.0;
/// Joints whose chain defines the height used to compare skeletons: spine to head, and one leg.
constexpr int kHeightJoints[] = {3, 6, 9, 12, 15, 1, 4, 7};

/// (T, 22, 3) Y-up metres -> InterHuman's raw (T, 492) float32 (Z up; cols 0:66 positions,
/// 186:312 identity 6D rotations, zeros elsewhere).
torch::Tensor interhuman_raw(const torch::Tensor& joints_yup) {
  auto raw = motion::make_raw(motion::yup_to_raw_zup(joints_yup).to(torch::kFloat32));  // (T, 192)
  auto out = torch::zeros({raw.size(0), kInterHumanRawCols}, torch::kFloat32);
  out.slice(1, 0, kBodyPosCols).copy_(raw.slice(1, 0, kBodyPosCols));
  out.slice(1, kBodyRotBegin, kBodyRotEnd).copy_(raw.slice(1, kBodyPosCols, motion::kRawDim));
  return out;
}

/// Mirror image across x = 0 with left/right joints exchanged: (T, 22, 3) -> (T, 22, 3).
torch::Tensor mirror_x(const torch::Tensor& j) {
  std::vector<int64_t> perm;
  for (int i = 0; i < motion::kNumJoints; ++i) perm.push_back(motion::mirror_joint(i));
  auto out = j.index_select(1, torch::tensor(perm, torch::kLong)).clone();
  out.select(-1, 0).neg_();
  return out;
}

class Writer {
 public:
  Writer(fs::path root, const motion::CapsuleSet& caps) : root_(std::move(root)), caps_(caps) {
    fs::create_directories(root_ / "motions_processed" / "person1");
    fs::create_directories(root_ / "motions_processed" / "person2");
    fs::create_directories(root_ / "annots");
  }
  void add(const std::string& id, Split split, const torch::Tensor& p1, const torch::Tensor& p2,
           const std::vector<std::string>& captions, bool contact, io::Json info) {
    LF_INTERNAL_ASSERT(p1.sizes() == p2.sizes() && p1.size(0) >= 2, "mocap set item {}: persons differ in shape", id);
    io::write_npy((root_ / "motions_processed" / "person1" / (id + ".npy")).string(), interhuman_raw(p1));
    io::write_npy((root_ / "motions_processed" / "person2" / (id + ".npy")).string(), interhuman_raw(p2));
    std::string text;
    for (const auto& c : captions) text += c + "\n";
    io::write_file_atomic((root_ / "annots" / (id + ".txt")).string(), text);
    ids_[split].push_back(id);
    const auto pen = motion::summarize(motion::penetration(p1, p2, caps_));
    info.set("id", io::Json(id));
    info.set("split", io::Json(std::string(split_name(split))));
    info.set("frames", io::Json(p1.size(0)));
    info.set("contact", io::Json(contact));
    info.set("penetration_frames", io::Json(pen.penetrating_frames));
    info.set("captions", io::Json::array_of(captions));
    items_.push_back(std::move(info));
    frames_ += p1.size(0);
  }
  void finish() {
    for (Split s : {Split::kTrain, Split::kVal, Split::kTest}) {
      std::string text;
      for (const auto& id : ids_[s]) text += id + "\n";
      io::write_file_atomic((root_ / (std::string(split_name(s)) + ".txt")).string(), text);
    }
  }
  int64_t count(Split s) { return static_cast<int64_t>(ids_[s].size()); }
  int64_t frames() const { return frames_; }
  io::Json items() const { return io::Json::array(items_); }

 private:
  fs::path root_;
  const motion::CapsuleSet& caps_;
  std::map<Split, std::vector<std::string>> ids_;
  std::vector<io::Json> items_;
  int64_t frames_ = 0;
};

/// Per-bone comparison of a source's mapped skeleton with SMPL's (both scaled to the same height).
io::Json mapping_error(const std::vector<torch::Tensor>& medians, const torch::Tensor& ref,
                       const std::vector<std::string>& entries, double jitter_m) {
  auto out = io::Json::object();
  auto approx = io::Json::array();
  for (size_t j = 0; j < entries.size(); ++j)
    if (entries[j].find_first_of("+*") != std::string::npos || entries[j] == "derived")
      approx.push_back(io::Json(std::string(motion::kJointNames[j]) + " = " + entries[j]));
  out.set("approximate_joints", approx);
  if (jitter_m >= 0) out.set("kinect_bone_length_std_cm_before_cleaning", io::Json(jitter_m * kCm));
  if (medians.empty() || !ref.defined()) return out;
  auto src = torch::stack(medians).mean(0);                                    // (21)
  double hs = 0, hr = 0;
  for (int j : kHeightJoints) {
    hs += src[j - 1].item<double>();
    hr += ref[j - 1].item<double>();
  }
  const double scale = hr / hs;
  auto bones = io::Json::array();
  double sum_abs = 0;
  for (int j = 1; j < motion::kNumJoints; ++j) {
    const double s = src[j - 1].item<double>() * scale * kCm, r = ref[j - 1].item<double>() * kCm;
    auto b = io::Json::object();
    b.set("bone", io::Json(fmt::format("{}->{}", motion::kJointNames[static_cast<size_t>(motion::kParents[j])],
                                       motion::kJointNames[static_cast<size_t>(j)])));
    b.set("source_cm", io::Json(s));
    b.set("smpl_cm", io::Json(r));
    b.set("diff_cm", io::Json(s - r));
    bones.push_back(b);
    sum_abs += std::abs(s - r);
  }
  out.set("height_scale_to_smpl", io::Json(scale));
  out.set("mean_abs_bone_diff_cm", io::Json(sum_abs / (motion::kNumJoints - 1)));
  out.set("bones", bones);
  return out;
}

/// SMPL bone lengths (21) from a t2m_tgt_offsets JSON ("bone_lengths_m", 22 entries, [0] = root).
torch::Tensor reference_lengths(const std::string& path) {
  if (path.empty()) return {};
  const auto j = io::parse_json(io::read_file(path), path);
  LF_CHECK(j.is_object() && j.contains("bone_lengths_m") && j.at("bone_lengths_m").as_array().size() == 22,
           "{}: reference_skeleton: expected \"bone_lengths_m\" with 22 entries", path);
  std::vector<double> v;
  for (size_t i = 1; i < 22; ++i) v.push_back(j.at("bone_lengths_m")[i].as_number());
  return torch::tensor(v, torch::kFloat64);
}

const char* kReadme = R"(# lf mocap training set

Built by `lf dataset` (lf/data/mocap_set.h) from the real mocap of ../shared/data; manifest.json
lists every item, its source clips, split and placement. Layout: InterHuman's
(`motions_processed/person{1,2}/<id>.npy` (T, 492), `annots/<id>.txt`, `train.txt` / `val.txt` /
`test.txt`). The motion is the sources' own, mapped onto SMPL-22 joints; the licences below travel
with it and with any model trained on it.

* **Bandai-Namco-Research-Motiondataset-1 and -2** (ids `bn_*`): CC BY-NC 4.0, (c) Bandai Namco
  Research Inc. Research / non-commercial use only. Single-person clips; every pair was built by lf
  from two clips (a partner placed beside, behind or in front).
* **SBU Kinect Interaction v2.0** (ids `sbu_*`; Yun et al., CVPR-W 2012, Stony Brook University):
  research use only, per the dataset's authors.
* **CMU Graphics Lab Motion Capture Database** (ids `cmu_*`): free to use, the data may not be
  resold. The data used in this project was obtained from mocap.cs.cmu.edu. The database was
  created with funding from NSF EIA-0196217.
)";

}  // namespace

MocapSetReport build_mocap_set(const MocapSetConfig& cfg_in, const std::string& out_dir, const BuildProgress& progress) {
  auto cfg = cfg_in;
  validate_all(cfg);
  LF_CHECK(!out_dir.empty() && !fs::exists(out_dir), "dataset: output folder '{}' {}; remove it or choose another "
           "--out", out_dir, out_dir.empty() ? "is empty" : "already exists");
  const fs::path tmp = out_dir + ".partial." + std::to_string(::getpid());
  fs::remove_all(tmp);
  MocapSetReport rep;
  const auto ref = reference_lengths(cfg.reference_skeleton);
  auto mapping = io::Json::object();
  auto counts = io::Json::object();
  try {
    motion::CapsuleSet caps(cfg.capsules, torch::kCPU, torch::kFloat64);
    Writer w(tmp, caps);
    // Bandai-Namco: single clips -> built pairs.
    if (!cfg.bandai_namco.folders.empty()) {
      auto clips = load_bandai_namco(cfg.bandai_namco, rep.warnings, progress);
      assign_bn_splits(clips, cfg.split);
      std::vector<torch::Tensor> canon, medians;
      for (const auto& c : clips) {
        canon.push_back(canonical_start(c.joints));
        medians.push_back(median_bone_lengths(c.joints));
      }
      BvhSmplConfig map;
      io::load_config(cfg.bandai_namco.joint_map, map);
      mapping.set("bandai_namco", mapping_error(medians, ref, map.joints, -1));
      const auto plans = plan_bn_pairs(clips, cfg.bandai_namco, cfg.pairing, static_cast<uint64_t>(cfg.split.seed));
      int64_t made = 0;
      for (size_t i = 0; i < plans.size(); ++i) {
        if (progress) progress("Bandai-Namco pairs", static_cast<int64_t>(i), static_cast<int64_t>(plans.size()));
        const auto& p = plans[i];
        const auto& A = clips[p.a];
        const auto& B = clips[p.b];
        auto b = canon[p.b].slice(0, p.offset_b);
        if (p.mirror_b) b = mirror_x(b);
        auto pair = make_pair(canon[p.a], b, p.opt, caps);
        if (!pair) {
          ++rep.rejected_pairs;
          continue;
        }
        auto info = io::Json::object();
        info.set("source", io::Json(std::string("bandai_namco")));
        info.set("clips", io::Json::array_of(std::vector<std::string>{A.name, B.name}));
        info.set("formation", io::Json(std::string(formation_name(p.formation))));
        info.set("distance_m", io::Json(pair->distance));
        info.set("min_gap_m", io::Json(pair->min_gap_m));
        info.set("partner_offset_frames", io::Json(p.offset_b));
        info.set("partner_mirrored", io::Json(p.mirror_b));
        w.add(fmt::format("bn_{}_p{}", A.name, p.k), A.split, pair->person1, pair->person2,
              pair_captions(A.content, A.style, B.content, B.style, p.formation), false, std::move(info));
        ++made;
      }
      counts.set("bandai_namco_clips", io::Json(static_cast<int64_t>(clips.size())));
      counts.set("bandai_namco_pairs", io::Json(made));
    }
    // SBU: real pairs, per-session floors, cleaned.
    if (!cfg.sbu.archive.empty()) {
      SbuMapConfig map;
      io::load_config(cfg.sbu.joint_map, map);
      const auto clips = read_sbu(cfg.sbu.archive);
      const auto floors = sbu_session_floors(clips, map);
      std::vector<std::string> sessions;
      for (const auto& [s, f] : floors) sessions.push_back(s);
      const auto splits = sbu_session_splits(sessions, cfg.split);
      std::vector<torch::Tensor> medians;
      double jitter = 0;
      auto floor_json = io::Json::object();
      for (const auto& [s, f] : floors) {
        auto fj = io::Json::object();
        fj.set("tilt_deg", io::Json(std::atan(std::hypot(f.a, f.b)) * 180.0 / kPi));
        fj.set("residual_std_cm", io::Json(f.residual_std_m * kCm));
        floor_json.set(s, fj);
      }
      for (size_t i = 0; i < clips.size(); ++i) {
        if (progress) progress("SBU clips", static_cast<int64_t>(i), static_cast<int64_t>(clips.size()));
        const auto& c = clips[i];
        SbuCleanStats st;
        auto j = sbu_to_smpl22(c, map, &floors.at(c.session), &st);              // (2, T, 22, 3)
        jitter += st.bone_std_before_m / static_cast<double>(clips.size());
        medians.push_back(median_bone_lengths(j[0]));
        medians.push_back(median_bone_lengths(j[1]));
        auto info = io::Json::object();
        info.set("source", io::Json(std::string("sbu")));
        info.set("clips", io::Json::array_of(std::vector<std::string>{c.id}));
        info.set("class", io::Json(std::string(kSbuClassNames[static_cast<size_t>(c.action - 1)])));
        info.set("cleaning_max_move_m", io::Json(st.max_move_m));
        auto id = "sbu_" + c.id;
        std::replace(id.begin(), id.end(), '/', '_');
        w.add(id, splits.at(c.session), j[0], j[1], sbu_captions(c.action), sbu_has_contact(c.action), std::move(info));
      }
      auto m = mapping_error(medians, ref, map.joints, jitter);
      m.set("floor_per_session", floor_json);
      mapping.set("sbu", m);
      counts.set("sbu_clips", io::Json(static_cast<int64_t>(clips.size())));
    }
    // Real two-person BVH pairs.
    for (size_t i = 0; i < cfg.real_pairs.clips.size(); ++i) {
      const auto& entry = cfg.real_pairs.clips[i];
      const auto& rp = cfg.real_pairs;
      BvhSmplConfig map;
      io::load_config(rp.joint_maps[rp.joint_maps.size() == 1 ? 0 : i], map);
      std::vector<io::Bvh> chars;
      std::vector<std::string> stems;
      for (const auto& f : split(entry, "+")) {
        chars.push_back(io::read_bvh(f));
        stems.push_back(fs::path(f).stem().string());
      }
      LF_CHECK(chars.size() == 2, "real_pairs.clips[{}]: '{}': expected 'a.bvh+b.bvh'", i, entry);
      auto j = bvh_characters_to_smpl22(chars, map);                            // (2, T, 22, 3)
      mapping.set("real_pairs_" + std::to_string(i), mapping_error({median_bone_lengths(j[0]), median_bone_lengths(j[1])},
                                                                    ref, map.joints, -1));
      auto info = io::Json::object();
      info.set("source", io::Json(std::string("real_pairs")));
      info.set("clips", io::Json::array_of(stems));
      w.add("cmu_" + join(stems, "_"), Split::kTrain, j[0], j[1],
            split_captions(rp.captions[i], fmt::format("real_pairs.captions[{}]", i)),
            !rp.contact.empty() && rp.contact[i] != 0, std::move(info));
    }
    w.finish();
    rep.train = w.count(Split::kTrain);
    rep.val = w.count(Split::kVal);
    rep.test = w.count(Split::kTest);
    rep.items = rep.train + rep.val + rep.test;
    rep.frames = w.frames();
    counts.set("items", io::Json(rep.items));
    counts.set("train", io::Json(rep.train));
    counts.set("val", io::Json(rep.val));
    counts.set("test", io::Json(rep.test));
    counts.set("frames", io::Json(rep.frames));
    counts.set("rejected_pairs", io::Json(rep.rejected_pairs));
    rep.manifest = io::Json::object();
    rep.manifest.set("format", io::Json(std::string("lf-mocap-set")));
    rep.manifest.set("counts", counts);
    rep.manifest.set("mapping_error", mapping);
    rep.manifest.set("warnings", io::Json::array_of(rep.warnings));
    rep.manifest.set("config", io::Json(io::to_yaml(cfg)));
    rep.manifest.set("items", w.items());
    io::write_file_atomic((tmp / "manifest.json").string(), rep.manifest.dump());
    io::write_file_atomic((tmp / "README.md").string(), kReadme);
    fs::rename(tmp, out_dir);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  return rep;
}

}  // namespace lf::data
