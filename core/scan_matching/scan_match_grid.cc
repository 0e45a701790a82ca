#include "core/scan_matching/scan_match_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fleetslam {
namespace {

// Border of unknown cells kept around the blurred region: bicubic interpolation reads 2 cells beyond the
// cell a point falls in.
constexpr int kInterpolationPaddingCells = 2;

// Blur radius in cells: the kernel is truncated at 3 sigma.
int BlurRadiusCells(double sigma_m, double resolution_m) {
  if (sigma_m <= 0.0) return 0;
  return static_cast<int>(std::ceil(3.0 * sigma_m / resolution_m));
}

// Normalised 1D Gaussian, taps -radius..radius: the separable factor of seed 003 eq. 2.9.
std::vector<double> GaussianKernel(double sigma_m, double resolution_m, int radius) {
  std::vector<double> kernel(static_cast<std::size_t>(2 * radius + 1));
  double sum = 0.0;
  for (int k = -radius; k <= radius; ++k) {
    const double d_m = k * resolution_m;
    kernel[static_cast<std::size_t>(k + radius)] = std::exp(-d_m * d_m / (2.0 * sigma_m * sigma_m));
    sum += kernel[static_cast<std::size_t>(k + radius)];
  }
  for (double& k : kernel) k /= sum;
  return kernel;
}

// One separable pass along x (stride 1) or y (stride width); samples beyond the array are `outside`.
void Convolve1d(const std::vector<double>& kernel, int width, int height, bool along_x, float outside,
                std::vector<float>* values) {
  const int radius = static_cast<int>(kernel.size() / 2);
  std::vector<float> out(values->size());
  const auto at = [&](int ix, int iy) {
    if (ix < 0 || iy < 0 || ix >= width || iy >= height) return outside;
    return (*values)[static_cast<std::size_t>(iy) * static_cast<std::size_t>(width) + static_cast<std::size_t>(ix)];
  };
  for (int iy = 0; iy < height; ++iy) {
    for (int ix = 0; ix < width; ++ix) {
      double sum = 0.0;
      for (int k = -radius; k <= radius; ++k) {
        sum += kernel[static_cast<std::size_t>(k + radius)] * (along_x ? at(ix + k, iy) : at(ix, iy + k));
      }
      out[static_cast<std::size_t>(iy) * static_cast<std::size_t>(width) + static_cast<std::size_t>(ix)] =
          static_cast<float>(sum);
    }
  }
  *values = std::move(out);
}

}  // namespace

bool ScanMatchGridOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) { if (error) *error = m; return false; };
  if (!(std::isfinite(unknown_probability) && unknown_probability >= 0.0 && unknown_probability <= 1.0)) {
    return fail("unknown_probability: must be in [0, 1], got " + std::to_string(unknown_probability));
  }
  if (!(std::isfinite(smoothing_sigma_m) && smoothing_sigma_m >= 0.0)) {
    return fail("smoothing_sigma_m: must be finite and >= 0, got " + std::to_string(smoothing_sigma_m));
  }
  if (max_cells == 0) return fail("max_cells: must be > 0");
  return true;
}

// Clamped so that a far point maps to a far cell instead of overflowing an int.
int ScanMatchGrid::CellX(double x_m) const {
  return static_cast<int>(std::floor(std::clamp((x_m - origin_m_.x()) / resolution_m_, -1e9, 1e9)));
}

int ScanMatchGrid::CellY(double y_m) const {
  return static_cast<int>(std::floor(std::clamp((y_m - origin_m_.y()) / resolution_m_, -1e9, 1e9)));
}

StatusOr<ScanMatchGrid> ScanMatchGrid::FromProbabilities(double resolution_m, const Eigen::Vector2d& origin_m,
                                                         int width, int height,
                                                         const std::vector<float>& probabilities,
                                                         const ScanMatchGridOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgument("scan match grid options: " + error);
  if (!(std::isfinite(resolution_m) && resolution_m > 0.0)) {
    return InvalidArgument("resolution_m: must be finite and > 0, got " + std::to_string(resolution_m));
  }
  if (!origin_m.allFinite()) return InvalidArgument("origin_m: not finite");
  if (width <= 0 || height <= 0) {
    return InvalidArgument("width, height: must be > 0, got " + std::to_string(width) + " x " + std::to_string(height));
  }
  const int pad = BlurRadiusCells(options.smoothing_sigma_m, resolution_m) + kInterpolationPaddingCells;
  const double padded_cells = (static_cast<double>(width) + 2.0 * pad) * (static_cast<double>(height) + 2.0 * pad);
  if (padded_cells > static_cast<double>(options.max_cells) || padded_cells > std::numeric_limits<int>::max()) {
    return ResourceExhausted("scan match grid: " + std::to_string(static_cast<long long>(padded_cells)) +
                             " cells exceed max_cells " + std::to_string(options.max_cells));
  }
  if (probabilities.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    return InvalidArgument("probabilities: " + std::to_string(probabilities.size()) + " values for " +
                           std::to_string(width) + " x " + std::to_string(height) + " cells");
  }
  for (std::size_t i = 0; i < probabilities.size(); ++i) {
    const float p = probabilities[i];
    if (!std::isnan(p) && !(p >= 0.0f && p <= 1.0f)) {
      return InvalidArgument("probabilities[" + std::to_string(i) + "]: must be in [0, 1] or NaN (unknown)");
    }
  }

  ScanMatchGrid g;
  g.resolution_m_ = resolution_m;
  g.origin_m_ = origin_m - Eigen::Vector2d::Constant(pad * resolution_m);
  g.width_ = width + 2 * pad;
  g.height_ = height + 2 * pad;
  g.unknown_probability_ = static_cast<float>(options.unknown_probability);
  g.values_.assign(static_cast<std::size_t>(g.width_) * static_cast<std::size_t>(g.height_), g.unknown_probability_);
  for (int iy = 0; iy < height; ++iy) {
    for (int ix = 0; ix < width; ++ix) {
      const float p = probabilities[static_cast<std::size_t>(iy) * static_cast<std::size_t>(width) +
                                    static_cast<std::size_t>(ix)];
      if (std::isnan(p)) continue;
      g.values_[static_cast<std::size_t>(iy + pad) * static_cast<std::size_t>(g.width_) +
                static_cast<std::size_t>(ix + pad)] = p;
    }
  }
  const int radius = BlurRadiusCells(options.smoothing_sigma_m, resolution_m);
  if (radius > 0) {
    const std::vector<double> kernel = GaussianKernel(options.smoothing_sigma_m, resolution_m, radius);
    Convolve1d(kernel, g.width_, g.height_, /*along_x=*/true, g.unknown_probability_, &g.values_);
    Convolve1d(kernel, g.width_, g.height_, /*along_x=*/false, g.unknown_probability_, &g.values_);
  }
  return g;
}

StatusOr<ScanMatchGrid> ScanMatchGrid::FromProbabilityGrid(const ProbabilityGrid& grid,
                                                           const std::optional<CellBounds>& region,
                                                           const ScanMatchGridOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgument("scan match grid options: " + error);
  std::optional<CellBounds> bounds = region ? region : grid.KnownBounds();
  if (!bounds) return FailedPrecondition("scan match grid: the probability grid is empty and no region was given");
  if (bounds->max.x < bounds->min.x || bounds->max.y < bounds->min.y) {
    return InvalidArgument("region: max must not be below min");
  }
  const int64_t w = bounds->max.x - bounds->min.x + 1;
  const int64_t h = bounds->max.y - bounds->min.y + 1;
  if (static_cast<double>(w) * static_cast<double>(h) > static_cast<double>(options.max_cells)) {
    return ResourceExhausted("scan match grid: region of " + std::to_string(w) + " x " + std::to_string(h) +
                             " cells exceeds max_cells " + std::to_string(options.max_cells));
  }
  std::vector<float> probabilities(static_cast<std::size_t>(w * h), std::numeric_limits<float>::quiet_NaN());
  for (int64_t j = 0; j < h; ++j) {
    for (int64_t i = 0; i < w; ++i) {
      const std::optional<double> p = grid.Probability({bounds->min.x + i, bounds->min.y + j});
      if (p) probabilities[static_cast<std::size_t>(j * w + i)] = static_cast<float>(*p);
    }
  }
  const double res = grid.resolution_m();
  const Eigen::Vector2d origin_m(static_cast<double>(bounds->min.x) * res, static_cast<double>(bounds->min.y) * res);
  return FromProbabilities(res, origin_m, static_cast<int>(w), static_cast<int>(h), probabilities, options);
}

}  // namespace fleetslam
