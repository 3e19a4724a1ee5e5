#include "seal/agents/infra_inbox.hpp"

#include <chrono>
#include <type_traits>

#include "seal/idl/integrity.hpp"
#include "seal/idl/time.hpp"
#include "seal/scenarios/image_io.hpp"

namespace seal::agents {

InfraRule InfraRule::from(const ScenarioConfig& c) {
  InfraRule r;
  r.use_infra = c.rsu.enabled && c.vehicle.policy != StalenessPolicy::kVehicleOnly &&
                c.rsu.encoding != RsuEncoding::kNone;
  r.wants_tokens =
      c.rsu.encoding == RsuEncoding::kTokensFp16 || c.rsu.encoding == RsuEncoding::kTokensInt8;
  r.wants_image = c.rsu.enabled && !r.wants_tokens && c.rsu.encoding != RsuEncoding::kNone &&
                  c.rsu.encoding != RsuEncoding::kDescriptorOnly;
  r.descriptors = c.rsu.descriptor;
  r.staleness_ns = c.vehicle.staleness_ms * 1e6;
  return r;
}

const ReceivedStamp* InfraChoice::counted(const InfraRule& rule) const {
  if (frame) return &*frame;
  if (tokens) return &*tokens;
  if (!rule.wants_image && !rule.wants_tokens && descriptor) return &*descriptor;
  return nullptr;
}

long InfraChoice::index(const InfraRule& rule) const {
  if (!counted(rule)) return -1;
  if (frame) return static_cast<long>(frame->sample.frame_index());
  if (tokens) return static_cast<long>(tokens->sample.frame_index());
  return static_cast<long>(descriptor->sample.frame_index());
}

InfraInbox::InfraInbox(std::size_t max_sample_bytes, std::size_t keep)
    : max_sample_bytes_(max_sample_bytes), keep_(keep) {}

template <class T>
void InfraInbox::add(std::map<std::uint32_t, Received<T>>& map, T&& sample,
                     std::int64_t receive_wall_ns) {
  Received<T> r;
  r.receive_wall_ns = receive_wall_ns;
  r.capture_ns = idl::to_ns(sample.header().stamp());
  r.serialized_bytes = T::getCdrSerializedSize(sample);
  const bool damaged = !idl::intact(sample);
  std::lock_guard lock(mutex_);
  if (counting_) payload_bytes_ += r.serialized_bytes;
  if (damaged) {
    ++corrupt_;
    return;
  }
  if constexpr (!std::is_same_v<T, idl::SceneDescriptor>) {  // descriptors carry no image data
    if (sample.data().size() > max_sample_bytes_) {
      ++oversized_;
      return;
    }
  }
  const auto idx = sample.frame_index();
  r.sample = std::move(sample);
  map[idx] = std::move(r);
  while (map.size() > keep_) map.erase(map.begin());
  cv_.notify_all();
}

void InfraInbox::add_frame(idl::CameraFrame&& frame, std::int64_t receive_wall_ns) {
  add(frames_, std::move(frame), receive_wall_ns);
}

void InfraInbox::add_tokens(idl::VisualTokens&& tokens, std::int64_t receive_wall_ns) {
  add(tokens_, std::move(tokens), receive_wall_ns);
}

void InfraInbox::add_descriptor(idl::SceneDescriptor&& descriptor, std::int64_t receive_wall_ns) {
  add(descriptors_, std::move(descriptor), receive_wall_ns);
}

void InfraInbox::add_control(const idl::RunControl& m) {
  std::lock_guard lock(mutex_);
  if (m.agent_id() != "rsu" || !idl::intact(m)) return;
  if (m.command() == static_cast<unsigned char>(idl::RunCommand::kStart))
    start_t0_ = idl::to_ns(m.header().stamp());
  if (m.command() == static_cast<unsigned char>(idl::RunCommand::kFinished)) rsu_finished_ = true;
  cv_.notify_all();
}

void InfraInbox::set_counting(bool on) {
  std::lock_guard lock(mutex_);
  counting_ = on;
}

std::optional<std::int64_t> InfraInbox::wait_for_start(double timeout_s,
                                                       const std::atomic<bool>& stop) {
  std::unique_lock lock(mutex_);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!start_t0_ && !stop && std::chrono::steady_clock::now() < deadline) {
    cv_.wait_for(lock, std::chrono::milliseconds(100));
  }
  return start_t0_;
}

bool InfraInbox::has_tick(std::uint32_t k, const InfraRule& rule) const {
  const bool descriptor_ok = !rule.descriptors || descriptors_.count(k) > 0;
  if (rule.wants_image) return descriptor_ok && frames_.count(k) > 0;
  if (rule.wants_tokens) return descriptor_ok && tokens_.count(k) > 0;
  return descriptors_.count(k) > 0;
}

namespace {

// The newest entry of `map` not newer than tick k, if it is fresh at `tick_ns`.
template <class Map>
const typename Map::mapped_type* newest_fresh(const Map& map, std::size_t k, std::int64_t tick_ns,
                                              double staleness_ns) {
  for (auto it = map.rbegin(); it != map.rend(); ++it) {
    if (it->first > k) continue;
    if (static_cast<double>(tick_ns - it->second.capture_ns) > staleness_ns) return nullptr;
    return &it->second;
  }
  return nullptr;
}

}  // namespace

InfraChoice InfraInbox::choose(std::size_t k, std::int64_t tick_ns, const InfraRule& rule,
                               std::optional<std::int64_t> wait_until_wall_ns, const Clock& clock,
                               const std::atomic<bool>& stop) {
  InfraChoice out;
  if (!rule.use_infra) return out;
  std::unique_lock lock(mutex_);
  if (wait_until_wall_ns) {
    const auto idx = static_cast<std::uint32_t>(k);
    while (!has_tick(idx, rule) && !stop && clock.now_ns() < *wait_until_wall_ns) {
      cv_.wait_for(lock, std::chrono::milliseconds(2));
    }
  }
  if (rule.wants_image) {
    if (const auto* f = newest_fresh(frames_, k, tick_ns, rule.staleness_ns)) out.frame = *f;
  } else if (rule.wants_tokens) {
    if (const auto* t = newest_fresh(tokens_, k, tick_ns, rule.staleness_ns)) out.tokens = *t;
  }
  const long chosen = out.frame    ? static_cast<long>(out.frame->sample.frame_index())
                      : out.tokens ? static_cast<long>(out.tokens->sample.frame_index())
                                   : -1;
  const auto same =
      chosen >= 0 ? descriptors_.find(static_cast<std::uint32_t>(chosen)) : descriptors_.end();
  if (same != descriptors_.end()) {
    out.descriptor = same->second;
  } else if (const auto* d = newest_fresh(descriptors_, k, tick_ns, rule.staleness_ns)) {
    out.descriptor = *d;
  }
  return out;
}

std::uint64_t InfraInbox::payload_bytes() const {
  std::lock_guard lock(mutex_);
  return payload_bytes_;
}

std::uint64_t InfraInbox::oversized() const {
  std::lock_guard lock(mutex_);
  return oversized_;
}

std::uint64_t InfraInbox::corrupt() const {
  std::lock_guard lock(mutex_);
  return corrupt_;
}

bool InfraInbox::rsu_finished() const {
  std::lock_guard lock(mutex_);
  return rsu_finished_;
}

std::string decode_infra_frame(const idl::CameraFrame& f, int w, int h,
                               seal::scenarios::RgbImage& out) {
  const std::string& enc = f.encoding();
  if (enc == "jpeg" || enc == "png") {
    auto r = seal::scenarios::decode_rgb(f.data(), w, h);
    if (!r.ok()) return "infra_decode_error";
    out = std::move(r.image);
    return {};
  }
  if (enc == "raw") {
    if (f.width() == 0 || f.height() == 0 ||
        f.data().size() != static_cast<std::size_t>(f.width()) * f.height() * 3) {
      return "infra_raw_size_mismatch";
    }
    const seal::scenarios::RgbImage raw{static_cast<int>(f.width()),
                                        static_cast<int>(f.height()),
                                        {f.data().begin(), f.data().end()}};
    out = seal::scenarios::resize_rgb(raw, w, h);
    return {};
  }
  return "infra_unknown_encoding";
}

}  // namespace seal::agents
