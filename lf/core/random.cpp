#include "lf/core/random.h"

#include "lf/core/error.h"

namespace lf {
namespace {

/// Host noise to `device`. To CUDA through pinned memory without blocking the host: a copy from
/// pageable memory waits for the device's queue to drain (one synchronisation per draw).
torch::Tensor move_noise(const torch::Tensor& host, torch::Device device) {
  if (device.is_cpu()) return host;
  if (device.is_cuda()) return host.pin_memory().to(device, /*non_blocking=*/true);
  return host.to(device);
}

}  // namespace

uint64_t mix_seed(uint64_t a, uint64_t b) {
  uint64_t z = a * 0x9E3779B97F4A7C15ull + b + 0x632BE59BD9B4E5Bull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

torch::Generator make_generator(uint64_t seed) {
  return at::detail::createCPUGenerator(seed);
}

torch::Tensor randn(torch::IntArrayRef shape, torch::Generator& gen, torch::Device device) {
  return move_noise(torch::randn(shape, gen, torch::TensorOptions().dtype(torch::kFloat32)), device);
}

torch::Tensor rand(torch::IntArrayRef shape, torch::Generator& gen, torch::Device device) {
  return move_noise(torch::rand(shape, gen, torch::TensorOptions().dtype(torch::kFloat32)), device);
}

int64_t randint(int64_t n, torch::Generator& gen) {
  LF_INTERNAL_ASSERT(n > 0, "randint range must be positive, got {}", n);
  return torch::randint(n, {1}, gen, torch::TensorOptions().dtype(torch::kLong)).item<int64_t>();
}

}  // namespace lf
