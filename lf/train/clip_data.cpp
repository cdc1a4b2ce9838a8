// lf/train/clip_data.cpp — mocap clips -> InterGen training items (see clip_data.h).
#include "lf/train/clip_data.h"

#include <cmath>
#include <utility>

#include "lf/core/constants.h"
#include "lf/core/error.h"
#include "lf/core/strings.h"
#include "lf/core/random.h"
#include "lf/data/bvh_to_smpl.h"
#include "lf/io/bvh.h"
#include "lf/io/npy.h"
#include "lf/io/yaml_config.h"
#include "lf/motion/features.h"
#include "lf/motion/preprocess.h"
#include "lf/motion/skeleton.h"

namespace lf::train {
namespace {

constexpr double kSwapProbability = 0.5;  // InterHumanDataset: np.random.rand() > 0.5
constexpr double kDegToRad = kPi / 180.0;
constexpr const char* kCaptionSep = "|";

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// (T, 22, 3) Y-up metres from an .npy joint array.
torch::Tensor load_npy_joints(const std::string& path) {
  auto j = io::read_npy(path);
  LF_CHECK(j.dim() == 3 && j.size(1) == motion::kNumJoints && j.size(2) == 3,
           "{}: expected SMPL-22 joints (T, 22, 3), got {}", path, detail::shape_str(j.sizes().vec()));
  return j.to(torch::kFloat64);
}

/// One clip entry -> (P, T, 22, 3) float64 Y-up joints, P = 1 or 2.
torch::Tensor load_clip(const std::string& entry, const std::string& joint_map) {
  auto files = split(entry, "+");
  LF_CHECK(files.size() <= 2 && !files[0].empty() && !files.back().empty(),
           "data.clips: '{}': expected 'a.bvh', 'a.bvh+b.bvh' or .npy files", entry);
  bool npy = ends_with(files[0], ".npy");
  for (const auto& f : files)
    LF_CHECK(ends_with(f, ".npy") == npy && (npy || ends_with(f, ".bvh")),
             "data.clips: '{}': every file must be .bvh or every file .npy (got '{}')", entry, f);
  if (npy) {
    std::vector<torch::Tensor> js;
    for (const auto& f : files) js.push_back(load_npy_joints(f));
    int64_t T = js[0].size(0);
    for (const auto& j : js) T = std::min(T, j.size(0));
    for (auto& j : js) j = j.slice(0, 0, T);
    return torch::stack(js);  // (P, T, 22, 3)
  }
  LF_CHECK(!joint_map.empty(), "data.joint_maps: a BVH clip ('{}') needs a joint map YAML", entry);
  data::BvhSmplConfig map;
  io::load_config(joint_map, map);
  std::vector<io::Bvh> chars;
  for (const auto& f : files) chars.push_back(io::read_bvh(f));
  if (chars.size() == 1) return data::bvh_to_smpl22(chars[0], map).unsqueeze(0);
  return data::bvh_characters_to_smpl22(chars, map);
}

torch::Tensor to_raw(const torch::Tensor& joints_yup) {  // (T, 22, 3) -> (T, 192) float32 Z-up
  return motion::make_raw(motion::yup_to_raw_zup(joints_yup).to(torch::kFloat32));
}

double uniform(torch::Generator& gen) { return lf::rand({1}, gen).item<double>(); }

}  // namespace

void ClipDataConfig::visit_fields(lf::FieldVisitor& v) {
  v.field("clips", clips, {"clip entries: 'a.bvh+b.bvh' (a real pair), 'solo.bvh' (paired with a mirrored copy "
                           "facing it), or .npy SMPL-22 joints (T, 22, 3) Y up, 30 fps"});
  v.field("captions", captions, {"one entry per clip; alternative captions separated by ' | '"});
  v.field("joint_maps", joint_maps, {"BVH -> SMPL-22 joint map YAML (configs/data/*.yaml): one per clip, or one for all"});
  v.field("crop_min", crop_min, {"shortest random crop, raw frames", lf::Range{3, 10000}});
  v.field("crop_max", crop_max, {"longest random crop, raw frames (padded length = crop_max - 1)", lf::Range{3, 10000}});
  v.field("mirror_prob", mirror_prob, {"probability of the left/right mirror augmentation", lf::Range{0, 1}});
  v.field("swap_persons", swap_persons, {"random person swaps before and after canonicalisation (p = 0.5 each)"});
  v.field("partner_distance", partner_distance, {"metres between a solo clip and its mirrored partner", lf::Range{0.1, 20}});
  v.field("rigid_yaw_deg", rigid_yaw_deg, {"random yaw of the canonical pair in [-x, x] degrees (0 = off)", lf::Range{0, 180}});
  v.field("rigid_shift", rigid_shift, {"random x/z shift of the canonical pair in [-x, x] metres (0 = off)", lf::Range{0, 10}});
}

void ClipDataConfig::validate() const {
  LF_CHECK(crop_min <= crop_max, "data.crop_min ({}) must not exceed data.crop_max ({})", crop_min, crop_max);
  if (clips.empty()) return;  // checked when the dataset is built (the source may be interhuman)
  LF_CHECK(captions.size() == clips.size(), "data.captions: got {} entries for {} clips, expected one per clip",
           captions.size(), clips.size());
  LF_CHECK(joint_maps.size() <= 1 || joint_maps.size() == clips.size(),
           "data.joint_maps: got {} entries for {} clips, expected 1 or one per clip", joint_maps.size(), clips.size());
}

torch::Tensor mirrored_partner(const torch::Tensor& joints_yup, double distance) {
  LF_CHECK_SHAPE(joints_yup, {-1, motion::kNumJoints, 3}, "mirrored_partner joints (T, 22, 3)");
  auto j = joints_yup.to(torch::kFloat64);
  auto across = j[0][motion::kRightHip] - j[0][motion::kLeftHip];  // (3)
  // facing = y x across, in the floor plane
  auto fwd = torch::stack({across[2], torch::zeros_like(across[0]), -across[0]});
  LF_CHECK(fwd.norm().item<double>() > 1e-6, "mirrored_partner: the hips of frame 0 coincide; no facing direction");
  fwd = fwd / fwd.norm();
  auto root0 = j[0][0].clone();
  root0[1] = 0;
  auto centre = root0 + fwd * (distance / 2);                     // a point of the mirror plane
  auto d = ((j - centre) * fwd).sum(-1, true);                    // (T, 22, 1) signed distance
  auto reflected = j - 2 * d * fwd;                               // (T, 22, 3)
  std::vector<int64_t> perm(motion::kNumJoints);
  for (int i = 0; i < motion::kNumJoints; ++i) perm[static_cast<size_t>(i)] = motion::mirror_joint(i);
  return reflected.index_select(1, torch::tensor(perm, torch::kInt64)).to(joints_yup.scalar_type());
}

ClipDataset::ClipDataset(ClipDataConfig cfg) : cfg_(std::move(cfg)) {
  cfg_.validate();
  LF_CHECK(!cfg_.clips.empty(), "data.clips: no clips given (the bvh source needs at least one)");
  for (size_t i = 0; i < cfg_.clips.size(); ++i) {
    std::string map = cfg_.joint_maps.empty() ? "" : cfg_.joint_maps[cfg_.joint_maps.size() == 1 ? 0 : i];
    auto joints = load_clip(cfg_.clips[i], map);  // (P, T, 22, 3)
    LF_CHECK(joints.size(1) >= cfg_.crop_min, "data.clips: '{}' has {} frames at 30 fps, fewer than data.crop_min = {}",
             cfg_.clips[i], joints.size(1), cfg_.crop_min);
    auto p1 = joints[0];
    auto p2 = joints.size(0) == 2 ? joints[1] : mirrored_partner(p1, cfg_.partner_distance);
    raw_.push_back({to_raw(p1), to_raw(p2)});
    auto caps = split(cfg_.captions[i], kCaptionSep);
    for (const auto& c : caps) LF_CHECK(!c.empty(), "data.captions[{}]: empty caption in '{}'", i, cfg_.captions[i]);
    captions_.push_back(caps);
  }
}

data::InterHumanItem ClipDataset::get(int64_t index, torch::Generator& gen) const {
  LF_CHECK(index >= 0 && index < size(), "ClipDataset::get: index {} outside [0, {})", index, size());
  const auto& raw = raw_[static_cast<size_t>(index)];
  const auto& caps = captions_[static_cast<size_t>(index)];
  data::InterHumanItem item;
  item.name = cfg_.clips[static_cast<size_t>(index)];
  item.text = caps[static_cast<size_t>(randint(static_cast<int64_t>(caps.size()), gen))];
  const int64_t frames = raw[0].size(0);
  const int64_t hi = std::min(cfg_.crop_max, frames), lo = std::min(cfg_.crop_min, hi);
  const int64_t len = lo + randint(hi - lo + 1, gen);
  item.crop_start = randint(frames - len + 1, gen);
  auto m1 = raw[0].slice(0, item.crop_start, item.crop_start + len);  // (len, 192)
  auto m2 = raw[1].slice(0, item.crop_start, item.crop_start + len);
  if (uniform(gen) < cfg_.mirror_prob) {
    m1 = motion::swap_left_right(m1);
    m2 = motion::swap_left_right(m2);
    item.text = motion::swap_left_right_text(item.text);
    item.name += " (mirrored)";
  }
  item.swapped_before = cfg_.swap_persons && uniform(gen) > kSwapProbability;
  item.swapped_after = cfg_.swap_persons && uniform(gen) > kSwapProbability;
  const double yaw = (2 * uniform(gen) - 1) * cfg_.rigid_yaw_deg * kDegToRad;
  const double sx = (2 * uniform(gen) - 1) * cfg_.rigid_shift, sz = (2 * uniform(gen) - 1) * cfg_.rigid_shift;
  if (item.swapped_before) std::swap(m1, m2);

  const auto p1 = motion::process_person(m1), p2 = motion::process_person(m2);
  auto f1 = p1.features;                                                           // (len-1, 262)
  auto f2 = motion::rigid_transform(motion::relative_transform(p1, p2), p2.features);  // (len-1, 262)
  if (yaw != 0 || sx != 0 || sz != 0) {
    auto rel = torch::tensor({yaw / 2, sx, sz}, torch::kFloat32);  // rigid_transform rotates by 2 * angle
    f1 = motion::rigid_transform(rel, f1);
    f2 = motion::rigid_transform(rel, f2);
  }
  item.length = f1.size(0);
  item.motion1 = torch::zeros({max_frames(), motion::kFeatDim});  // (max_frames, 262), zero padded
  item.motion2 = torch::zeros({max_frames(), motion::kFeatDim});
  item.motion1.slice(0, 0, item.length).copy_(f1);
  item.motion2.slice(0, 0, item.length).copy_(f2);
  if (item.swapped_after) std::swap(item.motion1, item.motion2);
  return item;
}

data::InterHumanBatch ClipDataset::sample_batch(int64_t batch, torch::Generator& gen) const {
  LF_CHECK(batch > 0, "sample_batch: batch must be positive, got {}", batch);
  std::vector<data::InterHumanItem> items;
  for (int64_t i = 0; i < batch; ++i) items.push_back(get(randint(size(), gen), gen));
  return data::collate(items);
}

}  // namespace lf::train
