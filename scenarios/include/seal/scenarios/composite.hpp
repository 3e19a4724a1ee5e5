// The paper's weather-specific composite generation-quality score (SEAL-METHOD "Generation
// quality score"):
//   s_i = 1 - m_i / 100 for BRISQUE and FID, 1 - m_i for LPIPS and FADE, m_i for Semantic IoU,
//   each clamped to [0, 1] (the paper: "each metric is first normalized to the [0, 1] range";
//   the affine maps alone leave e.g. FADE > 1 negative, which would make the root undefined);
//   S = (sum_i w_i s_i)^(1/2), weights (snow / fog): LPIPS 0.30/0.20, BRISQUE 0.25/0.10,
//   FID 0.20/0.25, FADE 0.05/0.30, Semantic IoU 0.20/0.15 (each set sums to 1).
// When a network metric is not available its stand-in value is passed in the same slot; the
// caller records which (CompositeInputs). Pure functions, thread-safe.
#pragma once

#include <array>
#include <string>

#include "seal/scenarios/weather_view.hpp"

namespace seal::scenarios {

enum class QualityMetric { kLpips = 0, kBrisque = 1, kFid = 2, kFade = 3, kSemanticIou = 4 };
inline constexpr int kQualityMetrics = 5;

[[nodiscard]] const char* quality_metric_name(QualityMetric m);  // "lpips", "brisque", ...

// Raw metric values m_i, indexed by QualityMetric.
using MetricValues = std::array<double, kQualityMetrics>;

// Paper weights w_i for a weather, indexed by QualityMetric.
[[nodiscard]] MetricValues composite_weights(WeatherKind weather);

// s_i for one metric (clamped to [0, 1]; NaN stays NaN).
[[nodiscard]] double normalized_score(QualityMetric metric, double raw);

// S for a weather from raw metric values; NaN when any value is NaN.
[[nodiscard]] double composite_score(WeatherKind weather, const MetricValues& raw);

// Which value fed each slot: the metric itself or a named stand-in, e.g.
// {"ssim_distance", "brisque", "frechet_edge_stats", "fade", "edge_iou"}.
using CompositeInputs = std::array<std::string, kQualityMetrics>;

}  // namespace seal::scenarios
