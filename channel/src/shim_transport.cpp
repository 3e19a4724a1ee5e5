// Fast DDS adapter of the link model: descriptor, ChainingTransport, sender resource, worker.
#include "seal/channel/shim_transport.hpp"

#include <fastdds/rtps/network/SenderResource.h>
#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/common/LocatorsIterator.hpp>
#include <map>
#include <mutex>
#include <thread>

#include "seal/channel/link_model.hpp"
#include "seal/channel/random.hpp"

namespace seal::channel {

namespace rtps = eprosima::fastdds::rtps;
namespace frtps = eprosima::fastrtps::rtps;
using frtps::Locator_t;
using frtps::octet;

namespace {

Nanos steady_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::chrono::steady_clock::time_point to_time_point(Nanos ns) {
  return std::chrono::steady_clock::time_point(std::chrono::nanoseconds(ns));
}

// A LocatorsIterator over a contiguous array of locators. (Fast DDS's interface has a public
// non-virtual destructor; this final class is never deleted through it.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
class ArrayLocatorsIterator final : public rtps::LocatorsIterator {
 public:
  explicit ArrayLocatorsIterator(const Locator_t* p) : p_(p) {}
  LocatorsIterator& operator++() override {
    ++p_;
    return *this;
  }
  bool operator==(const LocatorsIterator& other) const override {
    return p_ == static_cast<const ArrayLocatorsIterator&>(other).p_;
  }
  bool operator!=(const LocatorsIterator& other) const override { return !(*this == other); }
  const rtps::Locator& operator*() const override { return *p_; }

 private:
  const Locator_t* p_;
};
#pragma GCC diagnostic pop

// One link with its lock.
struct LinkEntry {
  std::string label;
  std::string address;  // routes only ("*" = any)
  std::uint32_t port = 0;
  std::mutex mutex;
  Link link;
  LinkEntry(std::string l, LinkProfile p, std::uint64_t seed, std::shared_ptr<SharedMedium> m)
      : label(std::move(l)),
        link(std::move(p), std::make_unique<SeededUniform>(derive_seed(seed, label)),
             std::move(m)) {}
};

// A copy of a datagram for later delivery, with the bit a corrupt delivery flips.
std::shared_ptr<std::vector<octet>> delayed_copy(const octet* buf, uint32_t size,
                                                 const Delivery& d) {
  auto data = std::make_shared<std::vector<octet>>(buf, buf + size);
  if (d.corrupt) (*data)[d.corrupt_bit / 8] ^= static_cast<octet>(1u << (d.corrupt_bit % 8));
  return data;
}

// What a scheduled datagram the shutdown drops counts on its link.
std::function<void()> count_shutdown_drop(LinkEntry& e, uint32_t size) {
  return [&e, size] {
    std::lock_guard<std::mutex> lock(e.mutex);
    e.link.note_dropped(DropCause::kShutdown, size);
  };
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Shared state: links, inputs, counters. Outlives every transport made from the descriptor.
class ShimState final : public ShimHandle {
 public:
  explicit ShimState(const ShimConfig& config) : config_(config) {
    validate(config.egress, config.name + " egress");
    validate(config.ingress, config.name + " ingress");
    auto medium_for = [&](const LinkProfile& p) -> std::shared_ptr<SharedMedium> {
      if (p.medium.name.empty()) return nullptr;
      auto& m = media_[p.medium.name];
      if (!m) m = std::make_shared<SharedMedium>(p.medium);
      return m;
    };
    for (const auto& r : config.egress_routes) {
      validate(r.profile, config.name + " egress route " + r.address);
      auto e = std::make_unique<LinkEntry>(
          config.name + " egress " + r.address + ":" + std::to_string(r.port), r.profile,
          config.seed, medium_for(r.profile));
      e->address = r.address;
      e->port = r.port;
      routes_.push_back(std::move(e));
    }
    egress_ = std::make_unique<LinkEntry>(config.name + " egress default", config.egress,
                                          config.seed, medium_for(config.egress));
    ingress_ = std::make_unique<LinkEntry>(config.name + " ingress", config.ingress, config.seed,
                                           medium_for(config.ingress));
    distance_m_.store(config.distance_m);
    speed_mps_.store(config.speed_mps);
  }

  ChannelStats stats() const override {
    ChannelStats s;
    auto add = [&](LinkEntry& e) {
      std::lock_guard<std::mutex> lock(e.mutex);
      s.links.push_back({e.label, e.link.profile().name, e.link.counters()});
    };
    add(*egress_);
    for (const auto& r : routes_) add(*r);
    add(*ingress_);
    std::lock_guard<std::mutex> lock(lateness_mutex_);
    s.worker_lateness = lateness_;
    return s;
  }
  void set_distance_m(double d) override { distance_m_.store(d); }
  void set_positions(Position2d self, Position2d peer) override {
    distance_m_.store(std::hypot(self.x - peer.x, self.y - peer.y));
  }
  void set_speed_mps(double v) override { speed_mps_.store(v); }
  void set_scenario_clock(std::int64_t t0_wall_ns, double time_scale) override {
    time_scale_.store(time_scale);
    t0_wall_ns_.store(t0_wall_ns);
  }
  double distance_m() const override { return distance_m_.load(); }
  void set_ingress_tap(DatagramTap tap) override {
    std::lock_guard<std::mutex> lock(tap_mutex_);
    tap_ = std::make_shared<DatagramTap>(std::move(tap));
  }
  std::uint64_t pending() const override { return pending_.load(); }
  int active_transports() const override { return transports_.load(); }

  LinkEntry& egress_for(const Locator_t& loc) {
    if (!routes_.empty()) {
      const std::string addr = frtps::IPLocator::toIPv4string(loc);
      for (auto& r : routes_) {
        if ((r->address == "*" || r->address == addr) && (r->port == 0 || r->port == loc.port)) {
          return *r;
        }
      }
    }
    return *egress_;
  }
  LinkEntry& ingress() { return *ingress_; }
  LinkInputs inputs() const {
    LinkInputs in{distance_m_.load(), speed_mps_.load()};
    if (const std::int64_t t0 = t0_wall_ns_.load(); t0 != 0) {
      const auto wall = std::chrono::duration_cast<std::chrono::nanoseconds>(
                            std::chrono::system_clock::now().time_since_epoch())
                            .count();
      in.scenario_s = static_cast<double>(wall - t0) * 1e-9 * time_scale_.load();  // < 0: before 0
    }
    return in;
  }
  void tap(Nanos t, const octet* data, std::uint32_t bytes) {
    std::shared_ptr<DatagramTap> t_copy;
    {
      std::lock_guard<std::mutex> lock(tap_mutex_);
      t_copy = tap_;
    }
    if (t_copy && *t_copy) (*t_copy)(t, data, bytes);
  }
  const ShimConfig& config() const { return config_; }
  void note_lateness(Nanos ns) {
    std::lock_guard<std::mutex> lock(lateness_mutex_);
    lateness_.record(ns);
  }
  std::atomic<std::uint64_t> pending_{0};
  std::atomic<int> transports_{0};

 private:
  ShimConfig config_;
  std::map<std::string, std::shared_ptr<SharedMedium>> media_;
  std::vector<std::unique_ptr<LinkEntry>> routes_;
  std::unique_ptr<LinkEntry> egress_;
  std::unique_ptr<LinkEntry> ingress_;
  std::atomic<double> distance_m_{0.0};
  std::atomic<double> speed_mps_{-1.0};
  std::atomic<std::int64_t> t0_wall_ns_{0};  // 0: scenario clock not known
  std::atomic<double> time_scale_{1.0};
  std::mutex tap_mutex_;
  std::shared_ptr<DatagramTap> tap_;
  mutable std::mutex lateness_mutex_;
  Histogram lateness_;
};

// ---------------------------------------------------------------------------------------------
// Time-ordered task queue with one worker thread.
class Scheduler {
 public:
  struct Task {
    bool ingress = false;
    Locator_t channel;           // ingress: local locator the datagram arrived on
    std::function<void()> run;   // deliver
    std::function<void()> drop;  // account as dropped (shutdown / channel closed)
  };

  // When the creating thread runs under a real-time policy (SCHED_FIFO / SCHED_RR), the worker
  // gets one priority level more, so the threads it shares that policy with cannot delay
  // scheduled deliveries; under SCHED_OTHER nothing changes.
  explicit Scheduler(ShimState& state) : state_(state), thread_([this] { loop(); }) {
    int policy = 0;
    sched_param sp{};
    if (pthread_getschedparam(pthread_self(), &policy, &sp) == 0 &&
        (policy == SCHED_FIFO || policy == SCHED_RR) &&
        sp.sched_priority < sched_get_priority_max(policy)) {
      sp.sched_priority += 1;
      pthread_setschedparam(thread_.native_handle(), policy, &sp);
    }
  }
  ~Scheduler() { stop(); }

  void post(Nanos due, Task task) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopping_) {
        task.drop();
        return;
      }
      ++state_.pending_;
      tasks_.emplace(std::make_pair(due, seq_++), std::move(task));
    }
    cv_.notify_one();
  }

  // Drops every pending ingress task on a channel matching `match` and waits until no
  // matching task is being delivered.
  template <typename Match>
  void purge_ingress(Match match) {
    std::unique_lock<std::mutex> lock(mutex_);
    for (auto it = tasks_.begin(); it != tasks_.end();) {
      if (it->second.ingress && match(it->second.channel)) {
        it->second.drop();
        --state_.pending_;
        it = tasks_.erase(it);
      } else {
        ++it;
      }
    }
    idle_cv_.wait(lock, [&] { return !(running_ingress_ && match(running_channel_)); });
  }

  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopping_) return;
      stopping_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [key, task] : tasks_) {
      task.drop();
      --state_.pending_;
    }
    tasks_.clear();
  }

 private:
  void loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopping_) {
      if (tasks_.empty()) {
        cv_.wait(lock);
        continue;
      }
      const Nanos due = tasks_.begin()->first.first;
      const Nanos now = steady_now();
      if (now < due) {
        cv_.wait_until(lock, to_time_point(due));
        continue;
      }
      state_.note_lateness(now - due);
      Task task = std::move(tasks_.begin()->second);
      tasks_.erase(tasks_.begin());
      running_ingress_ = task.ingress;
      running_channel_ = task.channel;
      lock.unlock();
      task.run();
      lock.lock();
      --state_.pending_;
      running_ingress_ = false;
      idle_cv_.notify_all();
    }
  }

  ShimState& state_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::condition_variable idle_cv_;
  std::map<std::pair<Nanos, std::uint64_t>, Task> tasks_;
  std::uint64_t seq_ = 0;
  bool stopping_ = false;
  bool running_ingress_ = false;
  Locator_t running_channel_;
  std::thread thread_;  // last: starts after the members above exist
};

// ---------------------------------------------------------------------------------------------
class ShimTransport;

// Wraps a low-level sender resource; shares ownership with scheduled sends so a delayed
// datagram never uses a destroyed socket.
class ShimSenderResource final : public frtps::SenderResource {
 public:
  ShimSenderResource(ShimTransport& transport, std::unique_ptr<frtps::SenderResource> low);
  void add_locators_to_list(frtps::LocatorList_t& locators) const override {
    low_->add_locators_to_list(locators);
  }

 private:
  std::shared_ptr<frtps::SenderResource> low_;
};

struct ShimTransportDescriptor final : public rtps::ChainingTransportDescriptor {
  ShimTransportDescriptor(std::shared_ptr<rtps::TransportDescriptorInterface> low,
                          std::shared_ptr<ShimState> s)
      : ChainingTransportDescriptor(std::move(low)), state(std::move(s)) {}
  rtps::TransportInterface* create_transport() const override;
  std::shared_ptr<ShimState> state;
};

class ShimTransport final : public rtps::ChainingTransport {
 public:
  explicit ShimTransport(const ShimTransportDescriptor& d)
      : ChainingTransport(d), descriptor_(d), state_(d.state), scheduler_(*d.state) {
    ++state_->transports_;
  }

  ~ShimTransport() override {
    // Drop what is still scheduled (their sender resources die here, while the low-level
    // transport, a base-class member, still exists).
    scheduler_.stop();
    --state_->transports_;
  }

  rtps::TransportDescriptorInterface* get_configuration() override { return &descriptor_; }

  void shutdown() override {
    scheduler_.stop();
    low_level_transport_->shutdown();
  }

  bool OpenOutputChannel(rtps::SendResourceList& list, const Locator_t& loc) override {
    const std::size_t before = list.size();
    const bool ok = low_level_transport_->OpenOutputChannel(list, loc);
    if (ok) {
      for (std::size_t i = before; i < list.size(); ++i) {
        list[i].reset(new ShimSenderResource(*this, std::move(list[i])));
      }
    }
    return ok;
  }

  bool CloseInputChannel(const Locator_t& loc) override {
    scheduler_.purge_ingress(
        [&](const Locator_t& ch) { return low_level_transport_->DoInputLocatorsMatch(ch, loc); });
    return low_level_transport_->CloseInputChannel(loc);
  }

  // Unreachable in practice (OpenOutputChannel wraps resources in ShimSenderResource, which
  // calls egress()); kept correct: impairs with a non-owning resource pointer.
  bool send(frtps::SenderResource* low, const octet* buf, uint32_t size,
            frtps::LocatorsIterator* begin, frtps::LocatorsIterator* end,
            const std::chrono::steady_clock::time_point& timeout) override {
    return egress(std::shared_ptr<frtps::SenderResource>(std::shared_ptr<void>(), low), buf, size,
                  begin, end, timeout);
  }

  bool egress(const std::shared_ptr<frtps::SenderResource>& low, const octet* buf, uint32_t size,
              frtps::LocatorsIterator* begin, frtps::LocatorsIterator* end,
              const std::chrono::steady_clock::time_point& timeout) {
    const Nanos now = steady_now();
    const Nanos budget = std::max<Nanos>(0, std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                timeout - std::chrono::steady_clock::now())
                                                .count());
    const LinkInputs in = state_->inputs();
    std::vector<Locator_t> immediate;
    std::vector<std::pair<LinkEntry*, std::uint64_t>> immediate_links;
    for (; *begin != *end; ++(*begin)) {
      const Locator_t& loc = **begin;
      LinkEntry& e = state_->egress_for(loc);
      Verdict v;
      {
        std::lock_guard<std::mutex> lock(e.mutex);
        v = e.link.offer(now, size, in);
      }
      if (!v.delivered) continue;
      for (std::uint32_t i = 0; i < v.count; ++i) {
        const Delivery& d = v.deliveries[i];
        if (d.at_ns <= now && !d.corrupt) {
          immediate.push_back(loc);
          immediate_links.emplace_back(&e, v.wire_bytes);
          continue;
        }
        auto data = delayed_copy(buf, size, d);
        const std::uint64_t wire = v.wire_bytes;
        Scheduler::Task t;
        t.run = [low, data, loc, budget, &e, wire, now] {
          Locator_t dst[1] = {loc};
          ArrayLocatorsIterator b(dst), en(dst + 1);
          const Nanos t_send = steady_now();
          low->send(data->data(), static_cast<uint32_t>(data->size()), &b, &en,
                    to_time_point(t_send + budget));
          std::lock_guard<std::mutex> lock(e.mutex);
          e.link.note_delivered(data->size(), wire, t_send - now);
        };
        t.drop = count_shutdown_drop(e, size);
        scheduler_.post(d.at_ns, std::move(t));
      }
    }
    bool ok = true;
    if (!immediate.empty()) {
      ArrayLocatorsIterator b(immediate.data()), en(immediate.data() + immediate.size());
      ok = low->send(buf, size, &b, &en, timeout);
      const Nanos t_sent = steady_now();
      for (auto& [e, wire] : immediate_links) {
        std::lock_guard<std::mutex> lock(e->mutex);
        e->link.note_delivered(size, wire, t_sent - now);
      }
    }
    return ok;
  }

  void receive(rtps::TransportReceiverInterface* next, const octet* buf, uint32_t size,
               const Locator_t& local, const Locator_t& remote) override {
    const Nanos now = steady_now();
    LinkEntry& e = state_->ingress();
    Verdict v;
    {
      std::lock_guard<std::mutex> lock(e.mutex);
      v = e.link.offer(now, size, state_->inputs());
    }
    if (!v.delivered) return;
    for (std::uint32_t i = 0; i < v.count; ++i) {
      const Delivery& d = v.deliveries[i];
      if (d.at_ns <= now && !d.corrupt) {
        state_->tap(now, buf, size);
        next->OnDataReceived(buf, size, local, remote);
        std::lock_guard<std::mutex> lock(e.mutex);
        e.link.note_delivered(size, v.wire_bytes, steady_now() - now);
        continue;
      }
      auto data = delayed_copy(buf, size, d);
      const std::uint64_t wire = v.wire_bytes;
      ShimState* st = state_.get();
      Scheduler::Task t;
      t.ingress = true;
      t.channel = local;
      t.run = [next, data, local, remote, &e, wire, now, st] {
        const Nanos t_rx = steady_now();
        st->tap(t_rx, data->data(), static_cast<std::uint32_t>(data->size()));
        next->OnDataReceived(data->data(), static_cast<uint32_t>(data->size()), local, remote);
        std::lock_guard<std::mutex> lock(e.mutex);
        e.link.note_delivered(data->size(), wire, t_rx - now);
      };
      t.drop = count_shutdown_drop(e, size);
      scheduler_.post(d.at_ns, std::move(t));
    }
  }

 private:
  ShimTransportDescriptor descriptor_;
  std::shared_ptr<ShimState> state_;
  Scheduler scheduler_;
};

ShimSenderResource::ShimSenderResource(ShimTransport& transport,
                                       std::unique_ptr<frtps::SenderResource> low)
    : SenderResource(transport.kind()), low_(std::move(low)) {
  clean_up = [] {};  // the low-level resource cleans up when its last owner releases it
  send_lambda_ = [this, &transport](const octet* data, uint32_t size,
                                    frtps::LocatorsIterator* begin, frtps::LocatorsIterator* end,
                                    const std::chrono::steady_clock::time_point& timeout) {
    return transport.egress(low_, data, size, begin, end, timeout);
  };
}

rtps::TransportInterface* ShimTransportDescriptor::create_transport() const {
  return new ShimTransport(*this);
}

// ---------------------------------------------------------------------------------------------
std::shared_ptr<rtps::TransportDescriptorInterface> make_udp_descriptor(const UdpSettings& udp) {
  auto d = std::make_shared<rtps::UDPv4TransportDescriptor>();
  d->sendBufferSize = udp.send_buffer_bytes;
  d->receiveBufferSize = udp.receive_buffer_bytes;
  d->maxMessageSize = udp.max_message_bytes;
  d->interfaceWhiteList = udp.interface_whitelist;
  d->non_blocking_send = udp.non_blocking_send;
  return d;
}

ShimTransportParts make_shim_transport(const ShimConfig& config) {
  auto state = std::make_shared<ShimState>(config);
  auto desc = std::make_shared<ShimTransportDescriptor>(make_udp_descriptor(config.udp), state);
  return {desc, state};
}

void disable_intraprocess_delivery() {
  eprosima::fastrtps::LibrarySettingsAttributes settings =
      eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings();
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
}

std::shared_ptr<ShimHandle> install_shim(eprosima::fastdds::dds::DomainParticipantQos& qos,
                                         const ShimConfig& config) {
  disable_intraprocess_delivery();
  auto parts = make_shim_transport(config);
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.clear();
  qos.transport().user_transports.push_back(parts.descriptor);
  return parts.handle;
}

}  // namespace seal::channel
