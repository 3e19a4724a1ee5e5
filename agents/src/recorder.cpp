#include "recorder.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "seal/bag/info.hpp"
#include "seal/bag/writer.hpp"
#include "seal/idl/qos.hpp"
#include "seal/idl/topics.hpp"

namespace seal::agents {

std::string ros_topic_name(std::string_view dds_topic) {
  if (dds_topic.rfind("rt/", 0) == 0) dds_topic.remove_prefix(2);  // keep the leading '/'
  return std::string(dds_topic);
}

std::string ros_type_name(std::string_view dds_type) {
  // The "::"-separated parts, without the IDL's "dds_" module, joined by '/'.
  std::string out;
  while (!dds_type.empty()) {
    const auto at = dds_type.find("::");
    const std::string_view part = dds_type.substr(0, at);
    if (part != "dds_" && part != "dds") {
      if (!out.empty()) out += '/';
      out += part;
    }
    if (at == std::string_view::npos) break;
    dds_type.remove_prefix(at + 2);
  }
  if (!out.empty() && out.back() == '_') out.pop_back();
  return out;
}

std::string offered_qos_profiles(std::string_view dds_topic) {
  namespace t = idl::topics;
  idl::TopicKind kind = idl::TopicKind::kSensor;
  int depth = 0;
  if (dds_topic == t::kRunControl || dds_topic == t::kWorldControl) {
    kind = idl::TopicKind::kControl;
  } else if (dds_topic == t::kTrajectory) {
    kind = idl::TopicKind::kReliable;
  } else if (dds_topic == t::kVehicleObservation) {
    kind = idl::TopicKind::kReliable;
    depth = 8;  // the world's on-board preset
  } else if (dds_topic.rfind("rt/seal/infra/", 0) != 0) {
    return "";
  }
  const idl::QosPreset q{kind, depth > 0 ? depth : idl::default_preset(kind).depth};
  // rmw enums: history 1 keep_last; reliability 1 reliable, 2 best_effort; durability
  // 1 transient_local, 2 volatile; liveliness 1 automatic; durations 0 = the default.
  const bool reliable = q.kind != idl::TopicKind::kSensor;
  const bool transient = q.kind == idl::TopicKind::kControl;
  const char* unset = "\n    sec: 0\n    nsec: 0";
  return std::string("- history: 1\n  depth: ") + std::to_string(q.depth) +
         "\n  reliability: " + (reliable ? "1" : "2") +
         "\n  durability: " + (transient ? "1" : "2") + "\n  deadline:" + unset +
         "\n  lifespan:" + unset + "\n  liveliness: 1\n  liveliness_lease_duration:" + unset +
         "\n  avoid_ros_namespace_conventions: false";
}

std::int64_t host_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::vector<std::uint8_t> serialize_sample(eprosima::fastdds::dds::TopicDataType& type,
                                           const void* sample) {
  void* data = const_cast<void*>(sample);  // the generated API takes void*; it only reads
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload))
    throw std::runtime_error(std::string("cannot serialize a ") + type.getName());
  return {payload.data, payload.data + payload.length};
}

bool deserialize_sample(eprosima::fastdds::dds::TopicDataType& type,
                        const std::vector<std::uint8_t>& bytes, void* sample) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(bytes.size());
  try {
    return type.deserialize(&payload, sample);
  } catch (const std::exception&) {  // fastcdr throws NotEnoughMemoryException on short data
    return false;
  }
}

Recorder::Recorder(const std::filesystem::path& folder, std::vector<std::string> topics,
                   std::size_t max_queued_bytes)
    : folder_(folder),
      topics_(topics.begin(), topics.end()),
      max_queued_bytes_(max_queued_bytes),
      writer_(std::make_unique<seal::bag::Writer>(folder)) {
  thread_ = std::thread([this] { run(); });
}

Recorder::~Recorder() { close(); }

bool Recorder::wants(std::string_view dds_topic) const {
  return topics_.empty() || topics_.count(ros_topic_name(dds_topic)) > 0;
}

void Recorder::enqueue(std::string_view dds_topic, const char* dds_type,
                       std::vector<std::uint8_t> data, std::int64_t publication_ns,
                       std::optional<std::int64_t> reception_ns) {
  Item item{ros_topic_name(dds_topic), ros_type_name(dds_type), publication_ns, reception_ns,
            std::move(data)};
  {
    std::lock_guard lock(mutex_);
    if (closing_) return;
    if (queued_bytes_ + item.data.size() > max_queued_bytes_ && !queue_.empty()) {
      ++dropped_;
      ++dropped_by_topic_[item.topic];
      return;
    }
    queued_bytes_ += item.data.size();
    queue_.push_back(std::move(item));
  }
  cv_.notify_one();
}

void Recorder::attach(const std::string& name, std::string content) {
  std::lock_guard lock(mutex_);
  if (!closing_) attachments_[name] = std::move(content);
}

std::uint64_t Recorder::written() const {
  std::lock_guard lock(mutex_);
  return written_;
}

std::uint64_t Recorder::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

void Recorder::drop(std::string_view dds_topic) noexcept {
  std::lock_guard lock(mutex_);
  ++dropped_;
  try {
    ++dropped_by_topic_[ros_topic_name(dds_topic)];
  } catch (const std::exception&) {  // out of memory: the total still counts it
  }
}

// The writer thread: takes the queue in batches and writes them outside the lock; after an
// error it keeps draining (and dropping) so that callers never wait.
void Recorder::run() {
  std::map<std::string, int> ids;
  std::unique_lock lock(mutex_);
  while (true) {
    cv_.wait(lock, [&] { return closing_ || !queue_.empty(); });
    if (queue_.empty() && closing_) break;
    std::deque<Item> batch;
    batch.swap(queue_);
    queued_bytes_ = 0;
    lock.unlock();
    std::uint64_t done = 0;
    if (error_.empty()) {
      try {
        for (const Item& m : batch) {
          auto it = ids.find(m.topic);
          if (it == ids.end())
            it = ids.emplace(m.topic, writer_->add_topic({m.topic, m.type, "cdr",
                                                          offered_qos_profiles("rt" + m.topic)}))
                     .first;
          writer_->write(it->second, m.publication_ns, m.data, m.reception_ns);
          ++done;
        }
      } catch (const std::exception& e) {
        error_ = e.what();
      }
    }
    lock.lock();
    written_ += done;
    dropped_ += batch.size() - done;
    for (std::size_t i = done; i < batch.size(); ++i) ++dropped_by_topic_[batch[i].topic];
  }
  // Its drops per topic (seal-bag info's dropped column), zeros for the topics it stored.
  nlohmann::json drops = nlohmann::json::object();
  for (const auto& [topic, id] : ids) drops[topic] = 0;
  for (const auto& [topic, n] : dropped_by_topic_) drops[topic] = n;
  attachments_[seal::bag::kDroppedAttachment] = drops.dump();
  const auto attachments = std::move(attachments_);
  lock.unlock();
  try {
    if (error_.empty())
      for (const auto& [name, content] : attachments) writer_->attach(name, content);
    writer_->close();
  } catch (const std::exception& e) {
    if (error_.empty()) error_ = e.what();
  }
}

void Recorder::close() {
  {
    std::lock_guard lock(mutex_);
    if (closing_) return;
    closing_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
  if (!error_.empty())
    std::fprintf(stderr, "seal: recording %s failed: %s\n", folder_.c_str(), error_.c_str());
  std::fprintf(stderr, "seal: recorded %llu messages into %s (%llu dropped)\n",
               static_cast<unsigned long long>(written_), folder_.c_str(),
               static_cast<unsigned long long>(dropped_));
}

}  // namespace seal::agents
