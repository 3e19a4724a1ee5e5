// seal-bag report, the figures: one pass over each bag's messages (per-second counts, reception
// latency, frame indexes of the infrastructure topics, the vehicle's plans), then the RSU bag's
// frames matched against the vehicle's. The HTML is in report_html.cpp.
#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <stdexcept>
#include <system_error>

#include "seal/common/files.hpp"
#include "seal/idl/topics.hpp"

namespace seal::bag::report {
namespace fs = std::filesystem;

namespace {

constexpr std::string_view kInfraPrefix = "/seal/infra/";
constexpr std::string_view kPlanTopic = "/seal/vehicle/planned_trajectory";

bool is_infra(const std::string& topic) { return topic.rfind(kInfraPrefix, 0) == 0; }

// Deserializes CDR bytes with their encapsulation header (as a DataWriter serializes a sample,
// and as the Recorder stores it) into `out`. False, never a throw, for bytes that do not parse.
template <class PubSubType, class T>
bool from_cdr(const std::vector<std::uint8_t>& data, T& out) {
  static thread_local PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(data.size()));
  if (!data.empty()) std::memcpy(payload.data, data.data(), data.size());
  payload.length = static_cast<std::uint32_t>(data.size());
  try {
    return type.deserialize(&payload, &out);
  } catch (...) {  // Checked<> catches fastcdr's errors; this is for bad_alloc and the like
    return false;
  }
}

// What a message of a SEAL type gave: nothing known (another type), undecodable, or decoded
// (with the frame index of the frame-indexed types).
struct Decoded {
  bool known = false, ok = false;
  std::optional<std::uint32_t> frame_index;
};

// The infrastructure types carry frame_index; RunControl and EgoState are decoded only to count
// damaged CDR. The plan topic is decoded separately (decode_plan).
Decoded decode_indexed(const std::string& type, const std::vector<std::uint8_t>& data) {
  Decoded d;
  d.known = true;
  auto indexed = [&](auto sample, auto* tag) {
    using PubSub = std::remove_pointer_t<decltype(tag)>;
    d.ok = from_cdr<PubSub>(data, sample);
    if (d.ok) d.frame_index = sample.frame_index();
  };
  if (type == "seal_msgs/msg/CameraFrame") {
    indexed(idl::CameraFrame{}, static_cast<idl::CameraFramePubSubType*>(nullptr));
  } else if (type == "seal_msgs/msg/SceneDescriptor") {
    indexed(idl::SceneDescriptor{}, static_cast<idl::SceneDescriptorPubSubType*>(nullptr));
  } else if (type == "seal_msgs/msg/VisualTokens") {
    indexed(idl::VisualTokens{}, static_cast<idl::VisualTokensPubSubType*>(nullptr));
  } else if (type == "seal_msgs/msg/CooperativePerception") {
    indexed(idl::CooperativePerception{},
            static_cast<idl::CooperativePerceptionPubSubType*>(nullptr));
  } else if (type == "seal_msgs/msg/EgoState") {
    indexed(idl::EgoState{}, static_cast<idl::EgoStatePubSubType*>(nullptr));
  } else if (type == "seal_msgs/msg/RunControl") {
    idl::RunControl rc;
    d.ok = from_cdr<idl::RunControlPubSubType>(data, rc);
  } else {
    d.known = false;
  }
  return d;
}

std::optional<PlanTick> decode_plan(const Message& m, std::int64_t start_ns) {
  idl::PlannedTrajectory p;
  if (!from_cdr<idl::PlannedTrajectoryPubSubType>(m.data, p)) return std::nullopt;
  PlanTick t;
  t.t_s = static_cast<double>(m.publication_ns - start_ns) / 1e9;
  t.frame_index = p.frame_index();
  t.status = p.status();
  t.used_infrastructure = p.used_infrastructure();
  t.infra_age_ms = p.infra_age_ms();
  t.network_ms = p.network_ms();
  t.total_ms = p.total_ms();
  t.model_id = p.model_id();
  return t;
}

// One infrastructure sample: its frame index and times.
struct Sample {
  std::uint32_t frame_index = 0;
  std::int64_t publication_ns = 0;
  std::optional<std::int64_t> reception_ns;
};

// A bag after its one pass: the figures, plus what the cross-bag figures need.
struct Scanned {
  BagFigures figures;
  std::map<std::string, std::vector<Sample>> infra;     // per /seal/infra/* topic
  std::map<std::string, std::uint64_t> undecodable;     // per topic
  std::map<std::string, std::uint64_t> with_reception;  // per topic
  bool has_plan_topic = false;
  std::vector<PlanTick> plans;
  std::uint64_t plan_undecodable = 0;
};

// The bin width of the per-second counts: 1 s, or wider so that no chart has over 600 bars.
double bin_width_s(std::int64_t duration_ns) {
  const double s = static_cast<double>(duration_ns) / 1e9;
  return s > 600 ? std::ceil(s / 600) : 1.0;
}

// Reads every message of `reader` once into per-topic figures and the samples the cross-bag
// figures need. Throws BagError (from the cursor) when the db cannot be read.
Scanned scan(const Reader& reader) {
  Scanned s;
  s.figures.info = info(reader);
  const BagInfo& bi = s.figures.info;
  const double bin_s = bin_width_s(bi.duration_ns);
  const std::size_t bins =
      static_cast<std::size_t>(std::floor(static_cast<double>(bi.duration_ns) / 1e9 / bin_s)) + 1;
  std::map<std::string, std::size_t> index;  // topic name -> figures.topics position
  for (const TopicSummary& t : bi.topics) {
    index[t.topic.name] = s.figures.topics.size();
    TopicFigures f;
    f.name = t.topic.name;
    f.type = t.topic.type;
    f.bin_s = bin_s;
    f.per_bin.assign(t.message_count > 0 ? bins : 0, 0);
    s.figures.topics.push_back(std::move(f));
    if (t.topic.name == kPlanTopic) s.has_plan_topic = true;
  }
  auto cursor = reader.messages();
  for (Message m; cursor.next(m);) {
    TopicFigures& f = s.figures.topics[index.at(m.topic)];
    const double t_s = static_cast<double>(m.publication_ns - bi.start_ns) / 1e9;
    const auto bin = static_cast<std::size_t>(std::max(0.0, std::floor(t_s / bin_s)));
    ++f.per_bin[std::min(bin, f.per_bin.size() - 1)];
    if (m.reception_ns) {
      f.latency_ms.push_back({t_s, static_cast<double>(*m.reception_ns - m.publication_ns) / 1e6});
      ++s.with_reception[m.topic];
    }
    if (m.topic == kPlanTopic) {
      f.decoded = true;
      if (auto tick = decode_plan(m, bi.start_ns)) {
        s.plans.push_back(std::move(*tick));
      } else {
        ++f.undecodable;
        ++s.plan_undecodable;
      }
      continue;
    }
    const Decoded d = decode_indexed(f.type, m.data);
    f.decoded = d.known;
    if (d.known && !d.ok) ++f.undecodable;
    if (d.frame_index && is_infra(m.topic))
      s.infra[m.topic].push_back({*d.frame_index, m.publication_ns, m.reception_ns});
  }
  for (TopicFigures& f : s.figures.topics) {
    std::vector<double> ms;
    for (const Point& p : f.latency_ms) ms.push_back(p.y);
    f.latency = stats_of(std::move(ms));
    s.undecodable[f.name] = f.undecodable;
  }
  return s;
}

// Which agent recorded the bag, from what it holds first (reception times on /seal/infra/*:
// the vehicle; /seal/infra/* messages without: the RSU), then its folder name (bag-rsu,
// bag-vehicle, as seal-launch names them), then the plan topic (only the vehicle writes it).
void classify(Scanned& s) {
  BagFigures& f = s.figures;
  bool infra_any = false;
  for (const TopicSummary& t : f.info.topics) {
    if (!is_infra(t.topic.name) || t.message_count == 0) continue;
    infra_any = true;
    if (t.latency_count > 0) {
      f.side = Side::kVehicle;
      f.side_reason = "reception times on " + t.topic.name;
      return;
    }
  }
  if (infra_any) {
    f.side = Side::kRsu;
    f.side_reason = "/seal/infra/* messages without reception times";
    return;
  }
  const std::string name = f.info.folder.filename().string();
  if (name == "bag-rsu" || name == "bag-vehicle") {
    f.side = name == "bag-rsu" ? Side::kRsu : Side::kVehicle;
    f.side_reason = "folder name " + name;
  } else if (s.has_plan_topic) {
    f.side = Side::kVehicle;
    f.side_reason = "it holds " + std::string(kPlanTopic);
  } else {
    f.side_reason = "no /seal/infra/* messages, no plans, folder name not bag-rsu / bag-vehicle";
  }
}

// One infrastructure topic: the RSU's frames (its publication times) against the vehicle's
// received ones (its reception times); the first record of a frame index counts.
DeliveryFigures delivery(const std::string& topic, const std::vector<Sample>& sent,
                         const std::vector<Sample>& got, std::uint64_t undecodable) {
  DeliveryFigures d;
  d.topic = topic;
  d.undecodable = undecodable;
  std::map<std::uint32_t, std::int64_t> published, received;
  for (const Sample& s : sent) {
    ++d.sent_messages;
    published.emplace(s.frame_index, s.publication_ns);
  }
  for (const Sample& s : got) {
    if (!s.reception_ns) continue;  // not a received sample
    ++d.received_messages;
    received.emplace(s.frame_index, *s.reception_ns);
  }
  d.sent_frames = published.size();
  d.received_frames = received.size();
  std::vector<double> ms;
  for (const auto& [index, rx] : received) {
    const auto tx = published.find(index);
    if (tx == published.end()) {
      ++d.received_not_sent;
      continue;
    }
    const double latency = static_cast<double>(rx - tx->second) / 1e6;
    d.latency_ms.push_back({static_cast<double>(index), latency});
    ms.push_back(latency);
  }
  for (const auto& [index, tx] : published) {
    if (received.count(index) == 0) d.lost.push_back(index);
  }
  if (d.sent_frames > 0)
    d.lost_share = static_cast<double>(d.lost.size()) / static_cast<double>(d.sent_frames);
  d.latency = stats_of(std::move(ms));
  return d;
}

PlanFigures plan_figures(const Scanned& s) {
  PlanFigures p;
  p.bag = s.figures.info.folder.string();
  p.ticks = s.plans;
  p.undecodable = s.plan_undecodable;
  std::vector<double> total, age;
  std::uint64_t used = 0;
  for (const PlanTick& t : p.ticks) {
    if (t.status >= 0 && t.status <= 2) {
      ++p.status_counts[static_cast<std::size_t>(t.status)];
    } else {
      ++p.status_other;
    }
    total.push_back(t.total_ms);
    if (t.used_infrastructure) {  // its age, negative ones included (see PlanFigures)
      ++used;
      age.push_back(t.infra_age_ms);
    }
    if (std::find(p.model_ids.begin(), p.model_ids.end(), t.model_id) == p.model_ids.end())
      p.model_ids.push_back(t.model_id);
  }
  if (!p.ticks.empty())
    p.used_share = static_cast<double>(used) / static_cast<double>(p.ticks.size());
  p.total_ms = stats_of(std::move(total));
  p.infra_age_ms = stats_of(std::move(age));
  return p;
}

// With two bags of which only one is classified, the other is the other side.
void pair_sides(std::vector<Scanned>& scanned) {
  if (scanned.size() != 2) return;
  BagFigures& a = scanned[0].figures;
  BagFigures& b = scanned[1].figures;
  auto other = [](Side s) { return s == Side::kRsu ? Side::kVehicle : Side::kRsu; };
  if (a.side == Side::kUnknown && b.side != Side::kUnknown) {
    a.side = other(b.side);
    a.side_reason = "the other bag is the " + std::string(side_name(b.side)) + "'s";
  } else if (b.side == Side::kUnknown && a.side != Side::kUnknown) {
    b.side = other(a.side);
    b.side_reason = "the other bag is the " + std::string(side_name(a.side)) + "'s";
  }
}

}  // namespace

const char* side_name(Side side) {
  switch (side) {
    case Side::kRsu: return "RSU";
    case Side::kVehicle: return "vehicle";
    case Side::kUnknown: break;
  }
  return "unknown";
}

Stats stats_of(std::vector<double> values) {
  Stats s;
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  s.count = values.size();
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  s.min = values.front();
  s.max = values.back();
  auto at = [&](double p) {
    const double rank = p / 100.0 * static_cast<double>(values.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(rank));
    const auto hi = static_cast<std::size_t>(std::ceil(rank));
    return values[lo] + (values[hi] - values[lo]) * (rank - static_cast<double>(lo));
  };
  s.p50 = at(50);
  s.p95 = at(95);
  return s;
}

std::vector<fs::path> resolve_bags(const std::vector<std::string>& args) {
  std::vector<fs::path> out;
  for (const std::string& arg : args) {
    const fs::path p(arg);
    std::error_code ec;
    const bool run_folder =
        !fs::exists(p / "metadata.yaml", ec) &&
        (fs::is_directory(p / "bag-rsu", ec) || fs::is_directory(p / "bag-vehicle", ec));
    if (!run_folder) {
      out.push_back(p);
      continue;
    }
    for (const char* side : {"bag-rsu", "bag-vehicle"}) {
      if (fs::is_directory(p / side, ec)) out.push_back(p / side);
    }
  }
  if (out.empty() || out.size() > 2) {
    std::string names;
    for (const fs::path& p : out) names.append(" ").append(p.string());
    throw std::invalid_argument(
        "seal-bag report takes one or two bags (a run's bag-rsu and "
        "bag-vehicle, or a run folder holding them); got " +
        std::to_string(out.size()) + (names.empty() ? "" : ":" + names));
  }
  return out;
}

Report compute(const std::vector<const Reader*>& bags) {
  Report r;
  std::vector<Scanned> scanned;
  for (const Reader* reader : bags) {
    scanned.push_back(scan(*reader));
    classify(scanned.back());
  }
  pair_sides(scanned);
  const Scanned* rsu = nullptr;
  const Scanned* vehicle = nullptr;
  for (const Scanned& s : scanned) {
    if (s.figures.side == Side::kRsu && rsu == nullptr) rsu = &s;
    if (s.figures.side == Side::kVehicle && vehicle == nullptr) vehicle = &s;
  }
  if (scanned.size() == 2 && (rsu == nullptr || vehicle == nullptr)) {
    r.notes.push_back(
        "delivery not computed: the two bags are not one RSU and one vehicle bag "
        "(both classified " +
        std::string(side_name(scanned[0].figures.side)) + " / " +
        side_name(scanned[1].figures.side) + ")");
  }
  if (rsu != nullptr && vehicle != nullptr) {
    for (const auto& [topic, sent] : rsu->infra) {
      const auto got = vehicle->infra.find(topic);
      static const std::vector<Sample> kNone;
      const std::uint64_t bad = rsu->undecodable.count(topic) ? rsu->undecodable.at(topic) : 0;
      const std::uint64_t bad_v =
          vehicle->undecodable.count(topic) ? vehicle->undecodable.at(topic) : 0;
      r.delivery.push_back(
          delivery(topic, sent, got == vehicle->infra.end() ? kNone : got->second, bad + bad_v));
    }
  }
  // The plans: from the vehicle bag, else from whichever bag holds the topic.
  const Scanned* plans = vehicle != nullptr && vehicle->has_plan_topic ? vehicle : nullptr;
  for (const Scanned& s : scanned) {
    if (plans == nullptr && s.has_plan_topic) plans = &s;
  }
  if (plans != nullptr) r.plans = plan_figures(*plans);
  for (Scanned& s : scanned) {
    for (const TopicFigures& t : s.figures.topics) {
      if (t.undecodable > 0)
        r.notes.push_back(s.figures.info.folder.string() + " " + t.name + ": " +
                          std::to_string(t.undecodable) +
                          " messages whose CDR did not deserialize as " + t.type +
                          " (counted, left out of the frame and plan figures)");
    }
    r.bags.push_back(std::move(s.figures));
  }
  return r;
}

void check_output(const fs::path& out) {
  std::error_code ec;
  const fs::path parent = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  std::string why;
  if (fs::is_directory(out, ec)) {
    why = "it is a folder";
  } else if (!fs::is_directory(parent, ec)) {
    why = fs::exists(parent, ec) ? parent.string() + " is not a folder"
                                 : "no such folder " + parent.string();
  }
  if (!why.empty())
    throw std::invalid_argument("cannot write the report to " + out.string() + ": " + why);
}

void write_report(const fs::path& out, const std::string& html) {
  check_output(out);
  try {
    common::write_file_atomic(out, html);
  } catch (const std::exception& e) {
    throw std::invalid_argument("cannot write the report to " + out.string() + ": " + e.what());
  }
}

}  // namespace seal::bag::report
