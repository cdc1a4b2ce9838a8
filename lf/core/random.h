// lf/core/random.h — seeded torch::Generator helpers.
//
// All of lf's randomness comes from explicit CPU generators made here, never from the global RNG,
// so that a run is reproducible from its config alone and the same seed gives the same noise on
// CPU and CUDA (noise is drawn on the CPU and then moved to the target device).
#pragma once

#include <torch/torch.h>

#include <cstdint>

namespace lf {

/// A CPU generator seeded with `seed`.
torch::Generator make_generator(uint64_t seed);

/// A seed derived from `a` and `b` (splitmix64 of their combination): the generator of item b of a
/// run seeded with a, independent of which process or batch draws it.
uint64_t mix_seed(uint64_t a, uint64_t b);

/// Standard normal noise drawn on the CPU from `gen` (float32), then moved to `device`.
torch::Tensor randn(torch::IntArrayRef shape, torch::Generator& gen,
                    torch::Device device = torch::kCPU);

/// Uniform [0, 1) draws, same device rule.
torch::Tensor rand(torch::IntArrayRef shape, torch::Generator& gen,
                   torch::Device device = torch::kCPU);

/// Uniform integer in [0, n) from `gen` (for crops, shuffles, ...).
int64_t randint(int64_t n, torch::Generator& gen);

}  // namespace lf
