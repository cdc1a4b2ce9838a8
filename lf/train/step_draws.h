// lf/train/step_draws.h — the random draws of one training step for one data-parallel shard: the
// whole batch's item indices, timesteps and text-dropout draws come from the step's generator, each
// item's crop / person order / noise from its own generator (step seed, item), so a rank reads only
// the items of its shard and any number of ranks draws exactly the samples one process does
// (docs/distributed.md). A pure function of its arguments: workers may prepare steps ahead.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <functional>
#include <utility>

#include "lf/data/interhuman.h"

namespace lf::train {

struct StepDraws {
  data::InterHumanBatch batch;     ///< the shard's b items (collated)
  torch::Tensor t, noise, keep_u;  ///< (b,) timestep indices, (b, L, 524) noise, (b,) text-dropout draws
};

/// Item `index` of the dataset, cropped / ordered with `gen` (InterHumanDataset::get, ClipDataset::get).
using ItemFn = std::function<data::InterHumanItem(int64_t index, torch::Generator& gen)>;

/// Items [shard.first, shard.second) of a batch of n drawn from a dataset of `dataset_size`, with
/// timesteps in [0, num_timesteps), from the step's `seed`.
StepDraws draw_step(int64_t n, int64_t dataset_size, int64_t num_timesteps, uint64_t seed,
                    std::pair<int64_t, int64_t> shard, const ItemFn& item);

}  // namespace lf::train
