#include "seal/bag/info.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>
#include <system_error>

namespace seal::bag {
namespace fs = std::filesystem;

namespace {

TopicSummary summarize(const TopicMetadata& topic, const TopicStats* s) {
  TopicSummary t;
  t.topic = topic;
  if (s == nullptr) return t;
  t.message_count = s->count;
  t.first_ns = s->first_ns;
  t.last_ns = s->last_ns;
  if (s->count >= 2 && s->last_ns > s->first_ns) {
    t.rate_hz =
        static_cast<double>(s->count - 1) * 1e9 / static_cast<double>(s->last_ns - s->first_ns);
  }
  t.total_bytes = s->total_bytes;
  t.mean_bytes = static_cast<double>(s->total_bytes) / static_cast<double>(s->count);
  t.latency_count = s->latency_count;
  if (s->latency_count > 0) {
    t.latency_mean_ms = s->latency_mean_ns / 1e6;
    t.latency_min_ms = static_cast<double>(s->latency_min_ns) / 1e6;
    t.latency_max_ms = static_cast<double>(s->latency_max_ns) / 1e6;
  }
  return t;
}

std::uint64_t folder_size(const fs::path& folder) {
  std::uint64_t total = 0;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(folder, ec)) {
    if (e.is_regular_file(ec)) total += e.file_size(ec);
  }
  return total;
}

// 1704067200123456789 -> "2024-01-01 00:00:00.123456789 UTC (1704067200.123456789)"
std::string utc(std::int64_t ns) {
  std::int64_t sec = ns / 1000000000, frac = ns % 1000000000;
  if (frac < 0) {
    frac += 1000000000;
    --sec;
  }
  char out[128];
  std::snprintf(out, sizeof out, "%s (%" PRId64 ".%09" PRId64 ")", utc_time(ns, 9).c_str(), sec,
                frac);
  return out;
}

std::string bytes(std::uint64_t n) {
  char out[64];
  const double d = static_cast<double>(n);
  if (n < 1024) {
    std::snprintf(out, sizeof out, "%" PRIu64 " B", n);
  } else if (n < (std::uint64_t{1} << 20)) {
    std::snprintf(out, sizeof out, "%.1f KiB", d / 1024);
  } else if (n < (std::uint64_t{1} << 30)) {
    std::snprintf(out, sizeof out, "%.1f MiB", d / (1024 * 1024));
  } else {
    std::snprintf(out, sizeof out, "%.2f GiB", d / (1024.0 * 1024 * 1024));
  }
  return out;
}

std::string fixed(double v, int digits) {
  char out[64];
  std::snprintf(out, sizeof out, "%.*f", digits, v);
  return out;
}

// Seconds after the bag's start: "+0.900".
std::string after_start(std::int64_t ns) {
  char out[64];
  std::snprintf(out, sizeof out, "%+.3f", static_cast<double>(ns) / 1e9);
  return out;
}

// Rows of cells printed as left-aligned columns two spaces apart.
std::string table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width;
  for (const auto& row : rows) {
    width.resize(std::max(width.size(), row.size()));
    for (std::size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], row[i].size());
  }
  std::string out;
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t i = 0; i < row.size(); ++i) {
      line += row[i];
      if (i + 1 < row.size()) line += std::string(width[i] - row[i].size() + 2, ' ');
    }
    out += "  " + line + "\n";
  }
  return out;
}

std::vector<std::string> topic_row(const TopicSummary& t, std::int64_t start_ns) {
  const bool any = t.message_count > 0;
  std::string latency = "-";
  if (t.latency_mean_ms) {
    latency = fixed(*t.latency_mean_ms, 3) + " / " + fixed(*t.latency_max_ms, 3);
  }
  return {t.topic.name,
          t.topic.type,
          std::to_string(t.message_count),
          any ? after_start(t.first_ns - start_ns) : "-",
          any ? after_start(t.last_ns - start_ns) : "-",
          t.rate_hz ? fixed(*t.rate_hz, 3) : "-",
          std::to_string(t.total_bytes),
          any ? fixed(t.mean_bytes, 1) : "-",
          latency,
          t.dropped ? std::to_string(*t.dropped) : "-"};
}

// dropped.json into the topics' rows (topics without a row are kept apart).
void add_drops(const Reader& reader, BagInfo& b) {
  const auto text = reader.attachment(kDroppedAttachment);
  if (!text) return;
  const auto fail = [&](const std::string& why) {
    throw BagError(reader.db_file().string() + ": attachment " + kDroppedAttachment + ": " + why);
  };
  const nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) fail("not a JSON object");
  std::map<std::string, std::uint64_t> drops;
  for (const auto& [topic, n] : j.items()) {
    if (!n.is_number_unsigned()) fail("'" + topic + "' is not a count (" + n.dump() + ")");
    drops[topic] = n.get<std::uint64_t>();
  }
  b.dropped_total = 0;
  for (auto& t : b.topics) {
    const auto it = drops.find(t.topic.name);
    t.dropped = it == drops.end() ? 0 : it->second;
    if (it != drops.end()) drops.erase(it);
    *b.dropped_total += *t.dropped;
  }
  for (const auto& [topic, n] : drops) *b.dropped_total += n;
  b.dropped_without_messages = std::move(drops);
}

}  // namespace

BagInfo info(const Reader& reader) {
  BagInfo b;
  b.folder = reader.folder();
  b.storage_identifier = reader.metadata().storage_identifier;
  b.schema_version = reader.schema_version();
  b.ros_distro = reader.ros_distro();
  bool any = false;
  for (const auto& [id, topic] : reader.topics()) {
    const auto s = reader.stats().find(id);
    b.topics.push_back(summarize(topic, s == reader.stats().end() ? nullptr : &s->second));
    if (s == reader.stats().end()) continue;
    b.start_ns = any ? std::min(b.start_ns, s->second.first_ns) : s->second.first_ns;
    b.end_ns = any ? std::max(b.end_ns, s->second.last_ns) : s->second.last_ns;
    b.message_count += s->second.count;
    any = true;
  }
  b.duration_ns = b.end_ns - b.start_ns;
  std::error_code ec;
  const auto db_size = fs::file_size(reader.db_file(), ec);
  b.files.push_back({reader.db_file().lexically_relative(reader.folder()).string(),
                     ec ? 0 : static_cast<std::uint64_t>(db_size)});
  b.bag_size_bytes = folder_size(reader.folder());
  add_drops(reader, b);
  return b;
}

std::string utc_time(std::int64_t ns, int digits) {
  std::int64_t sec = ns / 1000000000, frac = ns % 1000000000;
  if (frac < 0) {
    frac += 1000000000;
    --sec;
  }
  digits = std::clamp(digits, 0, 9);
  const std::time_t t = static_cast<std::time_t>(sec);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char day[32];
  std::strftime(day, sizeof day, "%Y-%m-%d %H:%M:%S", &tm);
  std::int64_t scale = 1;
  for (int k = digits; k < 9; ++k) scale *= 10;
  char out[64];
  if (digits == 0)
    std::snprintf(out, sizeof out, "%s UTC", day);
  else
    std::snprintf(out, sizeof out, "%s.%0*" PRId64 " UTC", day, digits, frac / scale);
  return out;
}

std::string format_info(const BagInfo& b) {
  std::string files;
  for (const auto& f : b.files) {
    files += (files.empty() ? "" : ", ") + f.path + " (" + bytes(f.size_bytes) + ")";
  }
  std::string storage = b.storage_identifier;
  if (b.schema_version > 0) {
    storage += " (schema " + std::to_string(b.schema_version) +
               (b.ros_distro.empty() ? "" : ", ros_distro " + b.ros_distro) + ")";
  }
  std::string out;
  out += "Bag:        " + b.folder.string() + "\n";
  out += "Files:      " + files + "\n";
  out += "Bag size:   " + bytes(b.bag_size_bytes) + " (" + std::to_string(b.bag_size_bytes) +
         " bytes)\n";
  out += "Storage id: " + storage + "\n";
  out += "Duration:   " + fixed(static_cast<double>(b.duration_ns) / 1e9, 9) + " s\n";
  out += "Start:      " + (b.message_count > 0 ? utc(b.start_ns) : "-") + "\n";
  out += "End:        " + (b.message_count > 0 ? utc(b.end_ns) : "-") + "\n";
  out += "Messages:   " + std::to_string(b.message_count) + "\n";
  out += "Topics:     " + std::to_string(b.topics.size()) + "\n";
  if (b.dropped_total) {
    out += "Dropped:    " + std::to_string(*b.dropped_total) +
           " (messages the recorder could not store)";
    for (const auto& [topic, n] : b.dropped_without_messages)
      out += "; " + topic + " " + std::to_string(n) + " (none stored)";
    out += "\n";
  }
  if (b.topics.empty()) return out;
  std::vector<std::vector<std::string>> rows{{"topic", "type", "count", "first s", "last s",
                                              "rate Hz", "total B", "mean B", "latency mean/max ms",
                                              "dropped"}};
  for (const auto& t : b.topics) {
    rows.push_back(topic_row(t, b.start_ns));
    if (!b.dropped_total) rows.back().pop_back();
  }
  if (!b.dropped_total) rows.front().pop_back();
  return out + "\n" + table(rows);
}

std::string info_json(const BagInfo& b) {
  using nlohmann::json;
  const auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  json topics = json::array();
  for (const auto& t : b.topics) {
    topics.push_back({{"name", t.topic.name},
                      {"type", t.topic.type},
                      {"serialization_format", t.topic.serialization_format},
                      {"message_count", t.message_count},
                      {"first_ns", t.first_ns},
                      {"last_ns", t.last_ns},
                      {"rate_hz", opt(t.rate_hz)},
                      {"total_bytes", t.total_bytes},
                      {"mean_bytes", t.mean_bytes},
                      {"latency_count", t.latency_count},
                      {"latency_mean_ms", opt(t.latency_mean_ms)},
                      {"latency_min_ms", opt(t.latency_min_ms)},
                      {"latency_max_ms", opt(t.latency_max_ms)},
                      {"dropped", t.dropped ? json(*t.dropped) : json(nullptr)}});
  }
  json files = json::array();
  for (const auto& f : b.files) files.push_back({{"path", f.path}, {"size_bytes", f.size_bytes}});
  const json out = {{"folder", b.folder.string()},
                    {"storage_identifier", b.storage_identifier},
                    {"schema_version", b.schema_version},
                    {"ros_distro", b.ros_distro},
                    {"start_ns", b.start_ns},
                    {"end_ns", b.end_ns},
                    {"duration_ns", b.duration_ns},
                    {"message_count", b.message_count},
                    {"bag_size_bytes", b.bag_size_bytes},
                    {"files", files},
                    {"topics", topics},
                    {"dropped_total", b.dropped_total ? json(*b.dropped_total) : json(nullptr)},
                    {"dropped_without_messages", b.dropped_without_messages}};
  return out.dump(2) + "\n";
}

}  // namespace seal::bag
