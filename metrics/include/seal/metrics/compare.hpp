// Statistics for comparing two arms of an experiment evaluated on the same frames, each arm
// trained with several seeds (e.g. the planner with and without infrastructure images):
// an exact permutation test across the seeds (or, for seeds paired by their training start, a
// sign-flip test of the paired differences) and a bootstrap over clusters (worlds) of the
// paired per-frame differences. Used by seal-compare.
//
// Pure functions; thread-safe. Bad arguments throw std::invalid_argument saying which.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace seal::metrics {

// One-sided exact permutation test: pools the per-seed values of both arms, enumerates every
// split into arms of the original sizes, and returns the share of splits whose
// mean(b) - mean(a) is at least the observed one (ties count; the observed split is one of
// them, so p >= 1 / C(n_a + n_b, n_a)). A small p says b's seeds are higher than a's beyond
// what seed-to-seed spread explains. Both arms need >= 1 value; at most 2^20 splits.
[[nodiscard]] double permutation_p_greater(const std::vector<double>& a,
                                           const std::vector<double>& b);

// Number of splits permutation_p_greater enumerates: C(n_a + n_b, n_a).
[[nodiscard]] std::uint64_t permutation_splits(std::size_t n_a, std::size_t n_b);

// One-sided exact paired (sign-flip) test: `d` holds the per-pair differences b_i - a_i of two
// arms whose i-th runs share everything but the factor compared (e.g. the same training start).
// Under "no difference" each d_i is as likely to have either sign, so every one of the 2^n sign
// patterns is enumerated and the share whose mean is at least the observed mean is returned
// (ties count; the observed pattern is one of them, so p >= 2^-n). Needs 1 to 20 values.
[[nodiscard]] double sign_flip_p_greater(const std::vector<double>& d);

// Quantile of `values` (need not be sorted) by linear interpolation between order statistics
// (Hyndman-Fan type 7, R's default): q in [0, 1]; values non-empty.
[[nodiscard]] double quantile(std::vector<double> values, double q);

struct ClusterBootstrap {
  double mean = 0.0;          // mean over all frames' differences (frames pooled, not clusters)
  double lo = 0.0, hi = 0.0;  // percentile interval at `level`
  std::size_t clusters = 0, frames = 0;
  std::size_t clusters_positive = 0;  // clusters whose mean difference is > 0
  std::size_t clusters_negative = 0;  // ... < 0
};

// Bootstrap over clusters: `clusters[c]` holds the paired differences (b - a) of the frames of
// cluster c (frames of one world are correlated, so worlds, not frames, are resampled).
// Each of `resamples` draws picks clusters.size() clusters with replacement and takes the mean
// over all their frames; [lo, hi] are the (1 - level) / 2 and (1 + level) / 2 quantiles of the
// draws. Deterministic for a given seed (std::mt19937_64). Needs >= 1 non-empty cluster, no
// empty cluster, resamples >= 1, level in (0, 1).
[[nodiscard]] ClusterBootstrap cluster_bootstrap(const std::vector<std::vector<double>>& clusters,
                                                 int resamples, double level, std::uint64_t seed);

// ROC AUC of `scores` for binary `labels` (true = positive), by the Mann-Whitney rank sum:
// the probability that a random positive scores above a random negative, ties counting one half.
// Needs equal sizes and at least one positive and one negative.
[[nodiscard]] double roc_auc(const std::vector<double>& scores, const std::vector<bool>& labels);

}  // namespace seal::metrics
