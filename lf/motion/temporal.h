// lf/motion/temporal.h — filters along the frame axis shared by the data cleaning (Kinect jitter,
// lf/data/cleanup.h) and the guidance terms (smooth per-frame offsets, lf/guidance): a centred
// Gaussian with edge replication, its normalised form for offsets known on some frames only, and
// per-frame rates.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <vector>

namespace lf::motion {

/// Kernel half-width in sigmas.
constexpr double kGaussianRadiusSigmas = 3.0;

/// The normalised taps gaussian_filter uses for sigma (> 0): 2r + 1 values, r = ceil(3 sigma), in
/// float64 (the filter casts them to the data's dtype).
std::vector<double> gaussian_taps(double sigma_frames);

/// Centred Gaussian filter along `dim` (frames) with edge replication; sigma in frames (0 = a
/// copy). Any shape and floating dtype; the kernel is normalised to sum 1, so constants and (away
/// from the ends) linear ramps pass unchanged.
torch::Tensor gaussian_filter(const torch::Tensor& x, double sigma_frames, int64_t dim = 0);

/// Per-frame rates along `dim` (frames): r[t] = x[t+1] − x[t], the last frame keeping the rate before
/// it (zeros for a single frame) — how lf's velocity channels follow a position change. Same shape as x.
torch::Tensor frame_rate(const torch::Tensor& x, int64_t dim);

/// Smooths values known where `weight` > 0 (weight broadcastable to x, e.g. a 0/1 frame mask):
/// filter(x · w) / max(filter(w), peak), peak = the kernel's centre weight. With every frame known
/// this is gaussian_filter(x); a lone known frame keeps its value and its neighbours get it times
/// a Gaussian falloff (no jump where the known frames end). sigma 0 returns x · w.
torch::Tensor masked_gaussian_filter(const torch::Tensor& x, const torch::Tensor& weight, double sigma_frames,
                                     int64_t dim);

}  // namespace lf::motion
