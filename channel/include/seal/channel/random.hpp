// Injected randomness for the link model.
//
// Every random decision of the channel draws one uniform number from a UniformSource. The
// production source is a std::mt19937_64 (its output sequence is fixed by the C++ standard, so a
// seed gives the same decisions on every platform); tests inject a ScriptedUniform that returns
// a hand-written sequence, so expected drop/delay sequences can be computed by hand.
// Non-uniform variates are produced by inverse CDF from one uniform each (never by
// std::*_distribution, whose algorithms are implementation-defined).
#pragma once

#include <cstdint>
#include <random>
#include <string_view>
#include <vector>

namespace seal::channel {

// A source of uniform numbers in [0, 1). Not thread-safe; one per link.
class UniformSource {
 public:
  virtual ~UniformSource() = default;
  // Next uniform in [0, 1).
  virtual double next() = 0;
};

// mt19937_64 seeded from a 64-bit seed; 53-bit resolution.
class SeededUniform final : public UniformSource {
 public:
  explicit SeededUniform(std::uint64_t seed) : engine_(seed) {}
  double next() override;

 private:
  std::mt19937_64 engine_;
};

// Returns the given values in order, then throws std::out_of_range (a test that draws more
// numbers than it scripted fails loudly). Values must lie in [0, 1).
class ScriptedUniform final : public UniformSource {
 public:
  explicit ScriptedUniform(std::vector<double> values);
  double next() override;
  // Number of values consumed so far.
  [[nodiscard]] std::size_t consumed() const { return next_; }

 private:
  std::vector<double> values_;
  std::size_t next_ = 0;
};

// Deterministic per-stream seed: mixes `seed` with a stream label (e.g. "egress/10.0.0.2:7411")
// through FNV-1a + splitmix64, so every link of a run gets an independent, reproducible stream.
[[nodiscard]] std::uint64_t derive_seed(std::uint64_t seed, std::string_view stream);

// netem-style correlated uniform: value = (1 - rho) * u + rho * last (rho in [0, 1]).
// With rho = 0 it returns u unchanged.
class CorrelatedUniform {
 public:
  explicit CorrelatedUniform(double rho = 0.0) : rho_(rho) {}
  double next(UniformSource& source);

 private:
  double rho_;
  double last_ = 0.0;
  bool has_last_ = false;
};

// Inverse CDF of the standard normal (Wichura AS241, |error| < 1e-15). p in (0, 1); p at 0
// or 1 is clamped to the nearest representable open-interval value.
[[nodiscard]] double normal_quantile(double p);
// CDF of the standard normal.
[[nodiscard]] double normal_cdf(double x);
// Inverse CDF of Gamma(shape 2, scale 1): solves 1 - e^-x (1 + x) = p.
[[nodiscard]] double gamma2_quantile(double p);
// CDF of Gamma(shape 2, scale 1).
[[nodiscard]] double gamma2_cdf(double x);

}  // namespace seal::channel
