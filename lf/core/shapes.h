// lf/core/shapes.h — the shape letters used in every `// (B, T, ...)` comment, and the device
// helper. Letters: B batch, T frames, P persons (2), J joints (22), D features per person (262),
// F pair features (524 = 2 x 262), L text tokens (77), W text width, E latent width, S steps.
#pragma once

#include <torch/torch.h>

#include <string>

namespace lf {

/// Parses "cpu", "cuda", "cuda:1"; throws lf::Error naming `where` on a bad or unavailable device.
torch::Device parse_device(const std::string& name, const std::string& where);

/// "(2, 3)" for a defined tensor, "an undefined tensor" otherwise (for error messages).
std::string shape_of(const torch::Tensor& t);

/// Throws lf::Error "<what>: expected a tensor (..., n), got <shape>" unless x is defined, has at
/// least one dimension and its last one is n.
void check_last_dim(const torch::Tensor& x, int64_t n, const char* what);

/// "lf <version> (libtorch <x.y.z>, <cpu|cuda>)".
std::string version_string();

/// The git commit the binary was built from ("<sha>", "<sha>+dirty" when tracked files had local
/// changes, "unknown" outside a checkout), for reports.
std::string git_commit();

}  // namespace lf
