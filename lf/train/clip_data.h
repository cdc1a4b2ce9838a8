// lf/train/clip_data.h — a small two-person training set built from mocap clips (BVH through
// lf/data/bvh_to_smpl.h, or SMPL-22 joint arrays), sampled through InterGen's item pipeline
// (random crop, person swaps before/after canonicalisation, process_person, person 2 into person
// 1's frame, zero padding) with mirroring and optional random rigid transforms as augmentation.
//
// A clip entry is "a.bvh+b.bvh" (two characters in one world frame and on one clock: a real pair),
// or a single "solo.bvh", which is paired with a MIRRORED COPY FACING IT: person 2 is person 1
// reflected across the vertical plane `partner_distance / 2` in front of person 1's frame-0 root
// (perpendicular to its frame-0 facing), with left/right joints exchanged so the copy is a valid
// skeleton. ".npy" files ((T, 22, 3) float, Y up, metres, 30 fps) may stand in for BVH files.
// Rotations are not available from joints: the 6D channels are the identity (as lf::motion::make_raw).
#pragma once

#include <torch/torch.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "lf/core/config.h"
#include "lf/data/interhuman.h"

namespace lf::train {

struct ClipDataConfig : lf::Config {
  std::vector<std::string> clips;       ///< "a.bvh+b.bvh" | "solo.bvh" | ".npy" joints (see header)
  std::vector<std::string> captions;    ///< one entry per clip; alternatives separated by " | "
  std::vector<std::string> joint_maps;  ///< BVH -> SMPL-22 map YAML per clip (one entry = every clip)
  int64_t crop_min = 40;                ///< raw frames per sample, drawn uniformly in [crop_min, crop_max]
  int64_t crop_max = 90;                ///< (clipped to the clip's length); padded length = crop_max - 1
  double mirror_prob = 0.5;             ///< swap_left_right of both persons + the mirrored caption
  bool swap_persons = true;             ///< InterHuman's random person swaps (p = 0.5 before and after)
  double partner_distance = 1.5;        ///< metres between a solo clip and its mirrored partner
  double rigid_yaw_deg = 0.0;           ///< random yaw in [-x, x] of the canonical pair (0 = off)
  double rigid_shift = 0.0;             ///< random x/z shift in [-x, x] metres of the canonical pair

  void visit_fields(lf::FieldVisitor& v) override;
  void validate() const override;
};

/// Person 2 for a solo clip: joints (T, 22, 3) Y up -> its mirror image across the vertical plane
/// at distance/2 in front of frame 0's root, left/right joints exchanged. (T, 22, 3).
torch::Tensor mirrored_partner(const torch::Tensor& joints_yup, double distance);

class ClipDataset {
 public:
  /// Loads every clip; lf::Error naming the clip / file / key for unreadable files, a joint map
  /// count that is neither 1 nor the clip count, captions of another count, or a clip shorter
  /// than crop_min frames.
  explicit ClipDataset(ClipDataConfig cfg);

  int64_t size() const { return static_cast<int64_t>(raw_.size()); }
  /// Padded feature length of every item (crop_max - 1).
  int64_t max_frames() const { return cfg_.crop_max - 1; }
  /// Raw frames of clip i (after resampling to 30 fps).
  int64_t clip_frames(int64_t i) const { return raw_.at(static_cast<size_t>(i))[0].size(0); }

  /// One sample of clip `index`; every random choice comes from `gen` in the order: caption,
  /// crop length, crop start, mirror, swap before, swap after, yaw, shift x, shift z.
  data::InterHumanItem get(int64_t index, torch::Generator& gen) const;
  /// `batch` samples of uniformly drawn clips, collated: motions (B, max_frames, 524).
  data::InterHumanBatch sample_batch(int64_t batch, torch::Generator& gen) const;

 private:
  ClipDataConfig cfg_;
  std::vector<std::array<torch::Tensor, 2>> raw_;  ///< per clip: raw (T, 192) Z-up, persons 1 and 2
  std::vector<std::vector<std::string>> captions_;
};

}  // namespace lf::train
