// lf/data/interhuman.h — the InterHuman dataset reader, as released in InterGen's
// datasets/interhuman.py + utils/preprocess.py:load_motion (spec §1.2, §1.3, §1.5, §1.7).
//
// Layout under data_root: **/person1/<id>.npy and the same path with person1 -> person2
// ((T, 492) each: 62 joint positions, 51 local 6D rotations), annots/<id>.txt (one caption a line;
// path = person1 path with motions_processed -> annots, person1 -> "", npy -> txt, as upstream),
// <split>.txt (ids, one a line) and an optional ignore_list.txt. Raw motion keeps cols 0:66 and
// 186:312 -> (T, 192). get() is __getitem__: random caption, random 300-frame crop, random person
// swap before processing, process_person on both, person 2 into person 1's frame, zero padding,
// random swap after. All randomness comes from the caller's generator, in the order: caption,
// crop start, swap-before draw, swap-after draw (each draw taken even when its swap is disabled, so
// toggling a swap never changes the other draws).
#pragma once

#include <torch/torch.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "lf/core/config.h"

namespace lf::data {

constexpr int64_t kInterHumanRawCols = 492;  ///< 62*3 positions + 51*6 rotations per raw file
constexpr int64_t kBodyPosCols = 66;         ///< cols 0:66 = 22 body joint positions
constexpr int64_t kBodyRotBegin = 186;       ///< cols 186:312 = 6D rotations of joints 1..21
constexpr int64_t kBodyRotEnd = 312;

struct InterHumanConfig : lf::Config {
  std::string data_root;          ///< DATA_ROOT (InterGen: ./data/interhuman_processed)
  std::string split = "train";    ///< train | val | test (reads <data_root>/<split>.txt)
  int64_t min_length = 15;        ///< raw frames; shorter files are skipped
  int64_t max_length = 300;       ///< raw frames cropped to / feature frames padded to
  bool mirror = true;             ///< train split only: add "<id>_swap" mirrored copies
  bool cache = true;              ///< keep raw (T, 192) motions (and mirrors) in RAM
  int64_t seed = 0;               ///< seed for make_generator() (the caller's item generator)
  bool swap_before = true;        ///< random person swap before canonicalisation (p = 0.5)
  bool swap_after = true;         ///< random person swap after canonicalisation (p = 0.5)
  /// Time stretch [lo, hi]: the item is played s times as fast (linear interpolation of the raw
  /// frames), s log-uniform in the range; {1, 1} = off, {s, s} = always s without a draw.
  std::vector<double> speed = {1.0, 1.0};

  void visit_fields(lf::FieldVisitor& v) override;
  void validate() const override;
};

/// One dataset entry (upstream data_list element).
struct InterHumanEntry {
  std::string name;                ///< "<id>" or "<id>_swap"
  std::string id;
  bool mirrored = false;
  std::vector<std::string> texts;  ///< captions (mirrored text for "_swap" entries)
  std::string path1, path2;        ///< person1 / person2 npy
  int64_t frames = 0;              ///< raw T
};

/// What the constructor found (no printing in lf/: callers log this).
struct InterHumanStats {
  int64_t split_ids = 0;       ///< ids listed in <split>.txt
  int64_t found = 0;           ///< person1 files of the split that were kept
  int64_t ignored = 0;         ///< skipped by ignore_list.txt
  int64_t too_short = 0;       ///< skipped: T < min_length
  int64_t not_in_split = 0;    ///< person1 files not listed in <split>.txt
};

struct InterHumanItem {
  std::string name;
  std::string text;
  torch::Tensor motion1;        ///< (max_length, 262) float32, zero padded
  torch::Tensor motion2;        ///< (max_length, 262) float32
  int64_t length = 0;           ///< valid frames (<= max_length - 1)
  int64_t crop_start = 0;       ///< raw frame the crop began at (after the time stretch)
  double speed = 1.0;           ///< time-stretch factor (1 = as recorded)
  bool swapped_before = false;  ///< persons exchanged before processing
  bool swapped_after = false;   ///< persons exchanged after canonicalisation
};

struct InterHumanBatch {
  torch::Tensor motions;        ///< (B, max_length, 524) float32 = [person a | person b]
  torch::Tensor lengths;        ///< (B) int64
  torch::Tensor mask;           ///< (B, max_length) float32, 1 = valid frame
  std::vector<std::string> texts;
  std::vector<std::string> names;
};

/// utils/preprocess.py:load_motion: (T, 492) npy -> (T, 192) float32 (cols 0:66 | 186:312).
/// lf::Error naming the file on a missing file or a shape other than (T, 492).
torch::Tensor load_interhuman_motion(const std::string& path);

class InterHumanDataset {
 public:
  /// Walks cfg.data_root; lf::Error naming the file for a missing split file, a person1 file
  /// without person2, a wrong column count, a frame-count mismatch or a missing annots file.
  explicit InterHumanDataset(InterHumanConfig cfg);

  int64_t size() const { return static_cast<int64_t>(entries_.size()); }
  const InterHumanEntry& entry(int64_t index) const;
  const std::vector<InterHumanEntry>& entries() const { return entries_; }
  const InterHumanStats& stats() const { return stats_; }
  const InterHumanConfig& config() const { return cfg_; }

  /// Raw (T, 192) float32 motion of person 1 or 2 of an entry (mirrored for "_swap" entries).
  torch::Tensor raw_motion(int64_t index, int person) const;

  /// __getitem__(index % size) with every random choice drawn from `gen`.
  InterHumanItem get(int64_t index, torch::Generator& gen) const;

  /// get() for each index, then collate().
  InterHumanBatch get_batch(const std::vector<int64_t>& indices, torch::Generator& gen) const;

  /// A CPU generator seeded with cfg.seed.
  torch::Generator make_generator() const;

 private:
  InterHumanConfig cfg_;
  std::vector<InterHumanEntry> entries_;
  std::vector<std::array<torch::Tensor, 2>> cached_;  ///< per entry when cfg.cache
  InterHumanStats stats_;
};

/// Time stretch of a (T, C) raw motion: frame k of the result is the linear interpolation of the
/// input at time k * speed, for every k with k * speed <= T - 1. float32 in, float32 out.
torch::Tensor time_stretch(const torch::Tensor& raw, double speed);

/// Stacks items: motions = cat(motion1, motion2, -1), lengths, 1/0 mask; lf::Error on an empty
/// list or items of different max_length.
InterHumanBatch collate(const std::vector<InterHumanItem>& items);

}  // namespace lf::data
