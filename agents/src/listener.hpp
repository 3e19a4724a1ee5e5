// A DataReaderListener that hands every valid sample its reader takes to a callback (the agents'
// receive paths). Private to seal::agents.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <mutex>
#include <optional>
#include <utility>

namespace seal::agents {

template <class T>
class Listener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Handler = std::function<void(T&&)>;
  // Sees each valid sample with its SampleInfo before the handler (the recorder).
  using Tap = std::function<void(const T&, const eprosima::fastdds::dds::SampleInfo&)>;
  explicit Listener(Handler h) : handler_(std::move(h)) {}
  // Set before the reader that uses this listener exists (no locking).
  void set_tap(Tap tap) { tap_ = std::move(tap); }
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (tap_) tap_(sample, info);
      handler_(std::move(sample));
    }
  }

 private:
  Handler handler_;
  Tap tap_;
};

// Samples a listener hands over, taken newest first: one that waited behind a newer one is late
// already (realtime clock), and in lockstep there is one at a time. Thread-safe.
template <class T>
class Latest {
 public:
  void push(T&& sample) {
    {
      std::lock_guard lock(mutex_);
      queue_.push_back(std::move(sample));
    }
    cv_.notify_one();
  }
  // The newest sample, waiting up to 100 ms for one; older ones are dropped and counted.
  std::optional<T> take() {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, std::chrono::milliseconds(100), [&] { return !queue_.empty(); });
    if (queue_.empty()) return std::nullopt;
    T out = std::move(queue_.back());
    skipped_ += static_cast<int>(queue_.size()) - 1;
    queue_.clear();
    return out;
  }
  [[nodiscard]] int skipped() const {
    std::lock_guard lock(mutex_);
    return skipped_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<T> queue_;
  int skipped_ = 0;
};

// Whether `reader` has a matched writer now.
[[nodiscard]] inline bool has_writer(eprosima::fastdds::dds::DataReader* reader) {
  eprosima::fastdds::dds::SubscriptionMatchedStatus s;
  reader->get_subscription_matched_status(s);
  return s.current_count > 0;
}

}  // namespace seal::agents
