#include "seal/perception/tracking.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace seal::perception {

namespace {

using Mat4 = std::array<double, 16>;  // row-major 4x4

double& at(Mat4& m, int r, int c) { return m[static_cast<std::size_t>(r * 4 + c)]; }
double at(const Mat4& m, int r, int c) { return m[static_cast<std::size_t>(r * 4 + c)]; }

Mat4 multiply(const Mat4& a, const Mat4& b) {
  Mat4 out{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      for (int k = 0; k < 4; ++k) at(out, r, c) += at(a, r, k) * at(b, k, c);
  return out;
}

Mat4 transpose(const Mat4& a) {
  Mat4 out{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) at(out, r, c) = at(a, c, r);
  return out;
}

}  // namespace

std::optional<std::array<double, 2>> ground_point(const GroundCamera& cam, double u, double v) {
  // Ray direction in the camera frame: K^-1 (u, v, 1) for a K without skew.
  const auto& K = cam.K;
  if (K[0] == 0.0 || K[4] == 0.0) return std::nullopt;
  const double dy = (v - K[5]) / K[4];
  const double dx = (u - K[2] - K[1] * dy) / K[0];
  const std::array<double, 3> d_cam = {dx, dy, 1.0};
  std::array<double, 3> d{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) d[r] += cam.R[static_cast<std::size_t>(r * 3 + c)] * d_cam[c];
  const double height = cam.t[2] - cam.ground_z;
  if (height <= 0.0 || d[2] >= -1e-12) return std::nullopt;
  const double s = height / -d[2];
  return std::array<double, 2>{cam.t[0] + s * d[0], cam.t[1] + s * d[1]};
}

// Constant velocity over dt with white-noise acceleration: x' = F x, P' = F P F^T + Q, with
// Q per axis sigma_a^2 [[dt^4/4, dt^3/2], [dt^3/2, dt^2]].
void Tracker::predict(Track& track, double t_s) const {
  const double dt = t_s - track.t_s;
  if (dt <= 0.0) return;
  track.x += track.vx * dt;
  track.y += track.vy * dt;
  Mat4 F{};
  for (int i = 0; i < 4; ++i) at(F, i, i) = 1.0;
  at(F, 0, 2) = at(F, 1, 3) = dt;
  Mat4 P = multiply(multiply(F, track.P), transpose(F));
  const double q = options_.accel_sigma * options_.accel_sigma;
  for (int axis = 0; axis < 2; ++axis) {
    at(P, axis, axis) += q * dt * dt * dt * dt / 4.0;
    at(P, axis, axis + 2) += q * dt * dt * dt / 2.0;
    at(P, axis + 2, axis) += q * dt * dt * dt / 2.0;
    at(P, axis + 2, axis + 2) += q * dt * dt;
  }
  track.P = P;
  track.t_s = t_s;
}

// Kalman update with a position measurement: H = [I 0], R = sigma^2 I.
void Tracker::correct(Track& track, const Measurement& m) const {
  const double r = options_.measurement_sigma_m * options_.measurement_sigma_m;
  const Mat4& P = track.P;
  // S = H P H^T + R (2x2) and its inverse.
  const double s00 = at(P, 0, 0) + r, s01 = at(P, 0, 1), s10 = at(P, 1, 0), s11 = at(P, 1, 1) + r;
  const double det = s00 * s11 - s01 * s10;
  if (std::abs(det) < 1e-18) return;
  const double i00 = s11 / det, i01 = -s01 / det, i10 = -s10 / det, i11 = s00 / det;
  // K = P H^T S^-1 (4x2): P's first two columns times S^-1.
  std::array<std::array<double, 2>, 4> gain{};
  for (int row = 0; row < 4; ++row) {
    gain[row][0] = at(P, row, 0) * i00 + at(P, row, 1) * i10;
    gain[row][1] = at(P, row, 0) * i01 + at(P, row, 1) * i11;
  }
  const double ex = m.x - track.x, ey = m.y - track.y;
  double* state[4] = {&track.x, &track.y, &track.vx, &track.vy};
  for (int row = 0; row < 4; ++row) *state[row] += gain[row][0] * ex + gain[row][1] * ey;
  // P = (I - K H) P.
  Mat4 updated = P;
  for (int row = 0; row < 4; ++row)
    for (int c = 0; c < 4; ++c)
      at(updated, row, c) -= gain[row][0] * at(P, 0, c) + gain[row][1] * at(P, 1, c);
  track.P = updated;
  track.confidence = m.score;
  track.last_measured_s = track.t_s;
  ++track.hits;
  track.confirmed = track.hits >= options_.confirm_hits;
  if (std::hypot(track.vx, track.vy) >= options_.heading_min_speed)
    track.heading = std::atan2(track.vy, track.vx);
}

Track Tracker::start(double t_s, const Measurement& m) {
  Track t;
  t.id = next_id_++;
  t.class_id = m.class_id;
  t.x = m.x;
  t.y = m.y;
  t.t_s = t.last_measured_s = t_s;
  t.confidence = m.score;
  t.hits = 1;
  t.confirmed = t.hits >= options_.confirm_hits;
  const double r = options_.measurement_sigma_m * options_.measurement_sigma_m;
  const double v = options_.initial_speed_sigma * options_.initial_speed_sigma;
  at(t.P, 0, 0) = at(t.P, 1, 1) = r;
  at(t.P, 2, 2) = at(t.P, 3, 3) = v;
  return t;
}

const std::vector<Track>& Tracker::update(double t_s, const std::vector<Measurement>& ms) {
  if (last_t_s_ && t_s < *last_t_s_)
    throw std::invalid_argument("Tracker::update: frames must come in time order");
  last_t_s_ = t_s;
  for (auto& track : tracks_) predict(track, t_s);
  // Every (distance, track, measurement) pair of one class within the gate, nearest first.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    for (std::size_t j = 0; j < ms.size(); ++j) {
      if (tracks_[i].class_id != ms[j].class_id) continue;
      const double d = std::hypot(ms[j].x - tracks_[i].x, ms[j].y - tracks_[i].y);
      if (d <= options_.gate_m) pairs.emplace_back(d, i, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> track_used(tracks_.size(), false), measurement_used(ms.size(), false);
  for (const auto& [d, i, j] : pairs) {
    if (track_used[i] || measurement_used[j]) continue;
    track_used[i] = measurement_used[j] = true;
    correct(tracks_[i], ms[j]);
  }
  std::erase_if(tracks_,
                [&](const Track& t) { return t_s - t.last_measured_s > options_.max_coast_s; });
  for (std::size_t j = 0; j < ms.size(); ++j) {
    if (!measurement_used[j]) tracks_.push_back(start(t_s, ms[j]));
  }
  return tracks_;
}

}  // namespace seal::perception
