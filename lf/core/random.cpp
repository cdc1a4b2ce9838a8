#include "lf/core/random.h"

#include "lf/core/error.h"

namespace lf {

torch::Generator make_generator(uint64_t seed) {
  return at::detail::createCPUGenerator(seed);
}

torch::Tensor randn(torch::IntArrayRef shape, torch::Generator& gen, torch::Device device) {
  return torch::randn(shape, gen, torch::TensorOptions().dtype(torch::kFloat32)).to(device);
}

torch::Tensor rand(torch::IntArrayRef shape, torch::Generator& gen, torch::Device device) {
  return torch::rand(shape, gen, torch::TensorOptions().dtype(torch::kFloat32)).to(device);
}

int64_t randint(int64_t n, torch::Generator& gen) {
  LF_INTERNAL_ASSERT(n > 0, "randint range must be positive, got {}", n);
  return torch::randint(n, {1}, gen, torch::TensorOptions().dtype(torch::kLong)).item<int64_t>();
}

}  // namespace lf
