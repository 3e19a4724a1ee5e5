// Generation-quality scoring of a transformed frame (SEAL-METHOD "Generation quality score").
//
// Computed always:
//   brisque  BRISQUE of the transformed dual-view image (brisque.hpp);
//   fade     FADE perceptual fog density of the transformed dual-view image (fade.hpp);
// Stand-ins, computed always, NEVER reported under the network metric's name:
//   ssim_distance       1 - mean SSIM (Gaussian window 11 / sigma 1.5, luminance) between original
//                       and transformed: stands in for LPIPS (a perceptual distance in [0, 1]);
//   frechet_edge_stats  squared Frechet distance between Gaussians fitted to per-16x16-patch edge
//                       statistics (gradient magnitude mean / std, four oriented gradient means,
//                       mean |Laplacian|, luminance std; in percent of the grey range) of the
//                       original and of the transformed image: stands in for FID (a distribution
//                       distance; per image here, per weather set in the summary);
//   edge_iou            IoU of the 3x3-dilated Canny edge maps (thresholds 50 / 150) of original
//                       and transformed: stands in for Semantic IoU (structure preservation).
// LPIPS, FID and Semantic IoU proper need pretrained networks (TorchScript); this build has no
// TorchScript runner outside model/, so FrameQuality::lpips / fid / semantic_iou stay empty and
// the composite uses the stand-ins, recorded in FrameQuality::inputs.
// The dual-view image is the two views resized to `score_width` each (INTER_AREA, the vehicle
// view's aspect) and concatenated along the width, as the planner sees them.
// Threading: a QualityScorer is not thread-safe (one per worker); free functions are reentrant.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "seal/scenarios/brisque.hpp"
#include "seal/scenarios/composite.hpp"
#include "seal/scenarios/fade.hpp"
#include "seal/scenarios/weather_view.hpp"

namespace seal::scenarios {

// 1 - mean SSIM of the luminance of two same-size BGR images.
[[nodiscard]] double ssim_distance(const cv::Mat& reference, const cv::Mat& test);
// IoU of the dilated Canny edge maps of two same-size BGR images (1 when both have no edges).
[[nodiscard]] double edge_iou(const cv::Mat& reference, const cv::Mat& test);

inline constexpr int kEdgeStatsDims = 8;
inline constexpr int kEdgeStatsPatch = 16;

// Per-patch edge statistics of a BGR image: CV_64FC1, one row per 16x16 patch, 8 columns.
[[nodiscard]] cv::Mat edge_stats_features(const cv::Mat& bgr);

// Running Gaussian fit (mean, covariance) of edge-statistics rows.
class EdgeStatsGaussian {
 public:
  void add(const cv::Mat& features);  // rows of edge_stats_features()
  [[nodiscard]] long count() const { return n_; }
  // Squared Frechet distance to another fit; NaN when either has fewer than 2 rows.
  [[nodiscard]] double frechet(const EdgeStatsGaussian& other) const;

 private:
  long n_ = 0;
  std::array<double, kEdgeStatsDims> sum_{};
  std::array<double, kEdgeStatsDims * kEdgeStatsDims> outer_{};
};

// Squared Frechet distance between the edge statistics of two images.
[[nodiscard]] double frechet_edge_stats(const cv::Mat& reference, const cv::Mat& test);

struct FrameQuality {
  double brisque = 0.0;
  double fade = 0.0;
  double ssim_distance = 0.0;
  double frechet_edge_stats = 0.0;
  double edge_iou = 0.0;
  std::optional<double> lpips;         // network metrics: set only when a network computed them
  std::optional<double> fid;
  std::optional<double> semantic_iou;
  double composite = 0.0;              // composite_score() over `values`
  MetricValues values{};               // raw values fed to the composite (stand-ins where needed)
  CompositeInputs inputs;              // what each slot of `values` is
};

struct QualityOptions {
  int score_width = 640;  // [px] per view, > 0
  std::filesystem::path brisque_dir = BrisqueScorer::default_model_dir();
  std::filesystem::path fade_models = default_fade_models_path();
};

class QualityScorer {
 public:
  // Loads the BRISQUE and FADE models; throws std::runtime_error naming a missing file.
  explicit QualityScorer(const QualityOptions& options = {});

  // Dual-view image at the scoring resolution (see file comment).
  [[nodiscard]] cv::Mat dual_view(std::span<const cv::Mat> views) const;

  // Scores one frame: `original` and `transformed` hold the same views (1 or 2) in the same
  // order. The edge features of both dual-view images are returned through the optional
  // pointers for set-level statistics.
  [[nodiscard]] FrameQuality score(WeatherKind weather, std::span<const cv::Mat> original,
                                   std::span<const cv::Mat> transformed,
                                   cv::Mat* original_edge_features = nullptr,
                                   cv::Mat* transformed_edge_features = nullptr);

  [[nodiscard]] const QualityOptions& options() const { return options_; }

 private:
  QualityOptions options_;
  BrisqueScorer brisque_;
  FadeModels fade_;
};

}  // namespace seal::scenarios
