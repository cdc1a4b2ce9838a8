// lf/train/step_draws.cpp — one step's sharded random draws (see step_draws.h).
#include "lf/train/step_draws.h"

#include <vector>

#include "lf/core/error.h"
#include "lf/core/random.h"
#include "lf/motion/features.h"
#include "lf/train/losses.h"

namespace lf::train {

StepDraws draw_step(int64_t n, int64_t dataset_size, int64_t num_timesteps, uint64_t seed,
                    std::pair<int64_t, int64_t> shard, const ItemFn& item) {
  const auto [lo, hi] = shard;
  LF_INTERNAL_ASSERT(0 <= lo && lo < hi && hi <= n, "draw_step: shard [{}, {}) of {} items", lo, hi, n);
  auto gen = make_generator(seed);
  std::vector<int64_t> idx;
  for (int64_t i = 0; i < n; ++i) idx.push_back(randint(dataset_size, gen));
  auto t = sample_timesteps(n, num_timesteps, gen);  // (n,)
  auto u = lf::rand({n}, gen);                       // (n,)
  std::vector<data::InterHumanItem> items;
  std::vector<torch::Tensor> noise;
  for (int64_t i = lo; i < hi; ++i) {
    auto g = make_generator(mix_seed(seed, static_cast<uint64_t>(i)));
    items.push_back(item(idx[static_cast<size_t>(i)], g));
    noise.push_back(lf::randn({items.back().motion1.size(0), 2 * motion::kFeatDim}, g));  // (L, 524)
  }
  return {data::collate(items), t.slice(0, lo, hi), torch::stack(noise), u.slice(0, lo, hi)};
}

}  // namespace lf::train
