// Generation-quality scoring: stand-in metrics and the frame scorer (see quality.hpp).
#include "seal/scenarios/quality.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

namespace seal::scenarios {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kSsimC1 = (0.01 * 255) * (0.01 * 255);
constexpr double kSsimC2 = (0.03 * 255) * (0.03 * 255);
constexpr int kCannyLow = 50;
constexpr int kCannyHigh = 150;
// Edge statistics are expressed in percent of the full grey range.
constexpr double kPercent = 100.0;

cv::Mat gray_float(const cv::Mat& bgr) {
  cv::Mat g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  cv::Mat f;
  g.convertTo(f, CV_32F);
  return f;
}

void check_pair(const cv::Mat& a, const cv::Mat& b, const char* what) {
  if (a.empty() || a.type() != CV_8UC3 || b.type() != CV_8UC3 || a.size() != b.size()) {
    throw std::invalid_argument(std::string(what) + ": expected two CV_8UC3 images of one size");
  }
}

using Vec = Eigen::Matrix<double, kEdgeStatsDims, 1>;
using Mat = Eigen::Matrix<double, kEdgeStatsDims, kEdgeStatsDims>;

Mat sqrt_psd(const Mat& m) {
  Eigen::SelfAdjointEigenSolver<Mat> es(0.5 * (m + m.transpose()));
  Vec ev = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
}

}  // namespace

double ssim_distance(const cv::Mat& reference, const cv::Mat& test) {
  check_pair(reference, test, "ssim_distance");
  const cv::Mat x = gray_float(reference);
  const cv::Mat y = gray_float(test);
  auto blur = [](const cv::Mat& m) {
    cv::Mat o;
    cv::GaussianBlur(m, o, cv::Size(11, 11), 1.5, 1.5, cv::BORDER_REPLICATE);
    return o;
  };
  const cv::Mat mx = blur(x);
  const cv::Mat my = blur(y);
  const cv::Mat sxx = blur(x.mul(x)) - mx.mul(mx);
  const cv::Mat syy = blur(y.mul(y)) - my.mul(my);
  const cv::Mat sxy = blur(x.mul(y)) - mx.mul(my);
  cv::Mat num = (2 * mx.mul(my) + kSsimC1).mul(2 * sxy + kSsimC2);
  cv::Mat den = (mx.mul(mx) + my.mul(my) + kSsimC1).mul(sxx + syy + kSsimC2);
  cv::Mat ssim;
  cv::divide(num, den, ssim);
  return 1.0 - cv::mean(ssim)[0];
}

double edge_iou(const cv::Mat& reference, const cv::Mat& test) {
  check_pair(reference, test, "edge_iou");
  auto edges = [](const cv::Mat& bgr) {
    cv::Mat g;
    cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
    cv::Mat e;
    cv::Canny(g, e, kCannyLow, kCannyHigh);
    cv::dilate(e, e, cv::Mat::ones(3, 3, CV_8U));
    return e;
  };
  const cv::Mat a = edges(reference);
  const cv::Mat b = edges(test);
  cv::Mat inter;
  cv::Mat uni;
  cv::bitwise_and(a, b, inter);
  cv::bitwise_or(a, b, uni);
  const double u = cv::countNonZero(uni);
  return u == 0.0 ? 1.0 : cv::countNonZero(inter) / u;
}

cv::Mat edge_stats_features(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    throw std::invalid_argument("edge_stats_features: expected a CV_8UC3 image");
  }
  cv::Mat g = gray_float(bgr) * (1.0 / 255.0);
  cv::Mat gx;
  cv::Mat gy;
  cv::Mat lap;
  cv::Sobel(g, gx, CV_32F, 1, 0, 3, 1.0 / 8.0, 0, cv::BORDER_REPLICATE);
  cv::Sobel(g, gy, CV_32F, 0, 1, 3, 1.0 / 8.0, 0, cv::BORDER_REPLICATE);
  cv::Laplacian(g, lap, CV_32F, 1, 0.25, 0, cv::BORDER_REPLICATE);
  const int pr = g.rows / kEdgeStatsPatch;
  const int pc = g.cols / kEdgeStatsPatch;
  cv::Mat out(pr * pc, kEdgeStatsDims, CV_64FC1);
  const double inv_n = 1.0 / (kEdgeStatsPatch * kEdgeStatsPatch);
  for (int py = 0; py < pr; ++py) {
    for (int px = 0; px < pc; ++px) {
      double s[kEdgeStatsDims + 2] = {};
      for (int y = py * kEdgeStatsPatch; y < (py + 1) * kEdgeStatsPatch; ++y) {
        const float* ax = gx.ptr<float>(y);
        const float* ay = gy.ptr<float>(y);
        const float* al = lap.ptr<float>(y);
        const float* ag = g.ptr<float>(y);
        for (int x = px * kEdgeStatsPatch; x < (px + 1) * kEdgeStatsPatch; ++x) {
          const double mag = std::sqrt(double(ax[x]) * ax[x] + double(ay[x]) * ay[x]);
          s[0] += mag;
          s[1] += mag * mag;
          s[2] += std::abs(ax[x]);
          s[3] += std::abs(ay[x]);
          s[4] += std::abs(ax[x] + ay[x]) * M_SQRT1_2;
          s[5] += std::abs(ax[x] - ay[x]) * M_SQRT1_2;
          s[6] += std::abs(al[x]);
          s[7] += ag[x];
          s[8] += double(ag[x]) * ag[x];
        }
      }
      double* f = out.ptr<double>(py * pc + px);
      const double mean_mag = s[0] * inv_n;
      const double mean_g = s[7] * inv_n;
      f[0] = mean_mag;
      f[1] = std::sqrt(std::max(0.0, s[1] * inv_n - mean_mag * mean_mag));
      f[2] = s[2] * inv_n;
      f[3] = s[3] * inv_n;
      f[4] = s[4] * inv_n;
      f[5] = s[5] * inv_n;
      f[6] = s[6] * inv_n;
      f[7] = std::sqrt(std::max(0.0, s[8] * inv_n - mean_g * mean_g));
      for (int i = 0; i < kEdgeStatsDims; ++i) f[i] *= kPercent;
    }
  }
  return out;
}

void EdgeStatsGaussian::add(const cv::Mat& features) {
  if (features.empty()) return;
  if (features.type() != CV_64FC1 || features.cols != kEdgeStatsDims) {
    throw std::invalid_argument("EdgeStatsGaussian::add: expected rows of edge_stats_features()");
  }
  for (int r = 0; r < features.rows; ++r) {
    const double* f = features.ptr<double>(r);
    for (int i = 0; i < kEdgeStatsDims; ++i) {
      sum_[static_cast<std::size_t>(i)] += f[i];
      for (int j = 0; j < kEdgeStatsDims; ++j) {
        outer_[static_cast<std::size_t>(i * kEdgeStatsDims + j)] += f[i] * f[j];
      }
    }
    ++n_;
  }
}

double EdgeStatsGaussian::frechet(const EdgeStatsGaussian& other) const {
  if (n_ < 2 || other.n_ < 2) return kNaN;
  auto fit = [](const EdgeStatsGaussian& g, Vec& mu, Mat& cov) {
    for (int i = 0; i < kEdgeStatsDims; ++i) mu(i) = g.sum_[static_cast<std::size_t>(i)] / g.n_;
    for (int i = 0; i < kEdgeStatsDims; ++i) {
      for (int j = 0; j < kEdgeStatsDims; ++j) {
        cov(i, j) = (g.outer_[static_cast<std::size_t>(i * kEdgeStatsDims + j)] - g.n_ * mu(i) * mu(j)) /
                    (g.n_ - 1);
      }
    }
  };
  Vec m1;
  Vec m2;
  Mat c1;
  Mat c2;
  fit(*this, m1, c1);
  fit(other, m2, c2);
  const Mat s1 = sqrt_psd(c1);
  const Mat cross = sqrt_psd(s1 * c2 * s1);
  return (m1 - m2).squaredNorm() + c1.trace() + c2.trace() - 2.0 * cross.trace();
}

double frechet_edge_stats(const cv::Mat& reference, const cv::Mat& test) {
  check_pair(reference, test, "frechet_edge_stats");
  EdgeStatsGaussian a;
  EdgeStatsGaussian b;
  a.add(edge_stats_features(reference));
  b.add(edge_stats_features(test));
  return a.frechet(b);
}

QualityScorer::QualityScorer(const QualityOptions& options)
    : options_(options), brisque_(options.brisque_dir), fade_(load_fade_models(options.fade_models)) {
  if (options.score_width <= 0) throw std::invalid_argument("QualityOptions.score_width must be > 0");
}

cv::Mat QualityScorer::dual_view(std::span<const cv::Mat> views) const {
  if (views.empty()) throw std::invalid_argument("dual_view: no views");
  const int w = options_.score_width;
  const int h = std::max(1, static_cast<int>(std::lround(static_cast<double>(views[0].rows) * w / views[0].cols)));
  std::vector<cv::Mat> scaled;
  for (const cv::Mat& v : views) {
    if (v.empty() || v.type() != CV_8UC3) throw std::invalid_argument("dual_view: expected CV_8UC3 views");
    cv::Mat s;
    cv::resize(v, s, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    scaled.push_back(s);
  }
  cv::Mat out;
  cv::hconcat(scaled, out);
  return out;
}

FrameQuality QualityScorer::score(WeatherKind weather, std::span<const cv::Mat> original,
                                  std::span<const cv::Mat> transformed, cv::Mat* original_edge_features,
                                  cv::Mat* transformed_edge_features) {
  if (original.size() != transformed.size()) {
    throw std::invalid_argument("QualityScorer::score: original and transformed view counts differ");
  }
  const cv::Mat a = dual_view(original);
  const cv::Mat b = dual_view(transformed);
  FrameQuality q;
  q.brisque = brisque_.score(b);
  q.fade = fade(b, fade_).density;
  q.ssim_distance = ssim_distance(a, b);
  const cv::Mat fa = edge_stats_features(a);
  const cv::Mat fb = edge_stats_features(b);
  EdgeStatsGaussian ga;
  EdgeStatsGaussian gb;
  ga.add(fa);
  gb.add(fb);
  q.frechet_edge_stats = ga.frechet(gb);
  q.edge_iou = edge_iou(a, b);
  if (original_edge_features != nullptr) *original_edge_features = fa;
  if (transformed_edge_features != nullptr) *transformed_edge_features = fb;
  q.values = {q.ssim_distance, q.brisque, q.frechet_edge_stats, q.fade, q.edge_iou};
  q.inputs = {"ssim_distance", "brisque", "frechet_edge_stats", "fade", "edge_iou"};
  q.composite = composite_score(weather, q.values);
  return q;
}

}  // namespace seal::scenarios
