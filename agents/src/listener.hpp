// A DataReaderListener that hands every valid sample its reader takes to a callback (the agents'
// receive paths). Private to seal::agents.
#pragma once

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <utility>

namespace seal::agents {

template <class T>
class Listener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Handler = std::function<void(T&&)>;
  explicit Listener(Handler h) : handler_(std::move(h)) {}
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) handler_(std::move(sample));
    }
  }

 private:
  Handler handler_;
};

// Whether `reader` has a matched writer now.
[[nodiscard]] inline bool has_writer(eprosima::fastdds::dds::DataReader* reader) {
  eprosima::fastdds::dds::SubscriptionMatchedStatus s;
  reader->get_subscription_matched_status(s);
  return s.current_count > 0;
}

}  // namespace seal::agents
