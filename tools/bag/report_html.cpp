// seal-bag report, the page: render_html() formats a Report as one self-contained HTML
// document: tables, and charts drawn here as inline SVG (no scripts, fonts or files besides).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "report.hpp"

namespace seal::bag::report {

namespace {

std::string fixed(double v, int digits) {
  char out[64];
  std::snprintf(out, sizeof out, "%.*f", digits, v);
  return out;
}

std::string percent(double share) { return fixed(100.0 * share, 1) + " %"; }

std::string bytes(std::uint64_t n) {
  const double d = static_cast<double>(n);
  if (n < 1024) return std::to_string(n) + " B";
  if (n < (std::uint64_t{1} << 20)) return fixed(d / 1024, 1) + " KiB";
  if (n < (std::uint64_t{1} << 30)) return fixed(d / (1024 * 1024), 1) + " MiB";
  return fixed(d / (1024.0 * 1024 * 1024), 2) + " GiB";
}

// A table row of escaped cells; `tag` td or th.
std::string row(const std::vector<std::string>& cells, const char* tag = "td") {
  std::string out = "<tr>";
  for (const std::string& c : cells)
    out += std::string("<") + tag + ">" + html_escape(c) + "</" + tag + ">";
  return out + "</tr>\n";
}

// ---- SVG charts ----------------------------------------------------------------------------

// A chart's plot area: data ranges mapped onto a w x h picture with margins for the axes.
struct Frame {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  double w = 720, h = 220;
  bool x_whole = false, y_whole = false;  // axes of whole numbers (indexes, counts)
  static constexpr double kLeft = 56, kRight = 16, kTop = 12, kBottom = 38;
  [[nodiscard]] double px(double x) const {
    return kLeft + (x - x0) / (x1 - x0) * (w - kLeft - kRight);
  }
  [[nodiscard]] double py(double y) const {
    return h - kBottom - (y - y0) / (y1 - y0) * (h - kTop - kBottom);
  }
};

// About five round tick values (1, 2 or 5 x 10^k apart) covering [lo, hi]; whole numbers only
// when `whole` (counts, frame indexes).
std::vector<double> ticks(double lo, double hi, bool whole) {
  const double span = hi - lo;
  const double raw = whole ? std::max(1.0, span / 5) : span / 5;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  std::vector<double> out;
  for (double v = std::ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push_back(v);
  return out;
}

std::string tick_label(double v) {
  if (std::fabs(v) < 1e-9) return "0";
  const double a = std::fabs(v);
  return fixed(v, a >= 100 || std::fabs(v - std::round(v)) < 1e-9 ? 0 : a >= 1 ? 1 : 3);
}

// A frame over [x0, x1] whose y range runs from min(0, ymin) to a little above ymax: latencies
// between two hosts' clocks can be negative.
Frame frame_for(double x0, double x1, double ymin, double ymax) {
  Frame f;
  f.x0 = x0;
  f.x1 = x1 > x0 ? x1 : x0 + 1;
  f.y0 = std::min(0.0, ymin * 1.08);
  f.y1 = ymax > 0 ? ymax * 1.08 : f.y0 < 0 ? 0 : 1;
  return f;
}

// The opening <svg>, the grid, the tick labels and the axis titles of a chart.
std::string svg_axes(const Frame& f, const std::string& xlabel, const std::string& ylabel) {
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + fixed(f.w, 0) +
                  "\" height=\"" + fixed(f.h, 0) + "\" viewBox=\"0 0 " + fixed(f.w, 0) + " " +
                  fixed(f.h, 0) + "\">\n";
  const double left = Frame::kLeft, right = f.w - Frame::kRight;
  const double top = Frame::kTop, bottom = f.h - Frame::kBottom;
  s += "<rect x=\"" + fixed(left, 1) + "\" y=\"" + fixed(top, 1) + "\" width=\"" +
       fixed(right - left, 1) + "\" height=\"" + fixed(bottom - top, 1) +
       "\" fill=\"#fafafa\" stroke=\"#999\"/>\n";
  for (double v : ticks(f.y0, f.y1, f.y_whole)) {
    const std::string y = fixed(f.py(v), 1);
    s += "<line x1=\"" + fixed(left, 1) + "\" y1=\"" + y + "\" x2=\"" + fixed(right, 1) +
         "\" y2=\"" + y + "\" stroke=\"#e3e3e3\"/><text x=\"" + fixed(left - 4, 1) + "\" y=\"" + y +
         "\" dy=\"4\" text-anchor=\"end\">" + tick_label(v) + "</text>\n";
  }
  for (double v : ticks(f.x0, f.x1, f.x_whole)) {
    const std::string x = fixed(f.px(v), 1);
    s += "<line x1=\"" + x + "\" y1=\"" + fixed(bottom, 1) + "\" x2=\"" + x + "\" y2=\"" +
         fixed(bottom + 4, 1) + "\" stroke=\"#999\"/><text x=\"" + x + "\" y=\"" +
         fixed(bottom + 16, 1) + "\" text-anchor=\"middle\">" + tick_label(v) + "</text>\n";
  }
  s += "<text x=\"" + fixed((left + right) / 2, 1) + "\" y=\"" + fixed(f.h - 4, 1) +
       "\" text-anchor=\"middle\">" + html_escape(xlabel) + "</text>\n";
  s += "<text x=\"12\" y=\"" + fixed((top + bottom) / 2, 1) +
       "\" text-anchor=\"middle\" transform=\"rotate(-90 12 " + fixed((top + bottom) / 2, 1) +
       ")\">" + html_escape(ylabel) + "</text>\n";
  return s;
}

std::string circle(const Frame& f, double x, double y, const char* colour) {
  return "<circle cx=\"" + fixed(f.px(x), 1) + "\" cy=\"" + fixed(f.py(y), 1) +
         "\" r=\"2.5\" fill=\"" + colour + "\"/>";
}

// A red tick at the foot of the plot area at x: "nothing here" (a lost frame, a tick without
// infrastructure).
std::string foot_mark(const Frame& f, double x) {
  const std::string px = fixed(f.px(x), 1);
  return "<line x1=\"" + px + "\" y1=\"" + fixed(f.py(f.y0), 1) + "\" x2=\"" + px + "\" y2=\"" +
         fixed(f.py(f.y0) - 10, 1) + "\" stroke=\"#d62728\" stroke-width=\"2\"/>";
}

// Messages per bin over the bag's time, as bars.
std::string rate_chart(const TopicFigures& t) {
  std::uint64_t top = 0;
  for (std::uint64_t c : t.per_bin) top = std::max(top, c);
  const double span = static_cast<double>(t.per_bin.size()) * t.bin_s;
  Frame f = frame_for(0, span, 0, static_cast<double>(top));
  f.y_whole = true;
  std::string s =
      svg_axes(f, "seconds after the bag's start",
               t.bin_s == 1 ? "messages / s" : "messages / " + fixed(t.bin_s, 0) + " s");
  for (std::size_t i = 0; i < t.per_bin.size(); ++i) {
    const double x = static_cast<double>(i) * t.bin_s;
    const double y = static_cast<double>(t.per_bin[i]);
    const double width = std::max(1.0, f.px(x + t.bin_s) - f.px(x) - 1);
    s += "<rect x=\"" + fixed(f.px(x), 1) + "\" y=\"" + fixed(f.py(y), 1) + "\" width=\"" +
         fixed(width, 1) + "\" height=\"" + fixed(f.py(0) - f.py(y), 1) +
         "\" fill=\"#1f77b4\"><title>" + fixed(x, 0) + " s: " + std::to_string(t.per_bin[i]) +
         "</title></rect>\n";
  }
  return s + "</svg>\n";
}

// Points (x, ms) as a scatter, and red foot marks at `marks`.
std::string scatter_chart(const std::vector<Point>& points, const std::vector<double>& marks,
                          double x0, double x1, bool x_whole, const std::string& xlabel,
                          const std::string& ylabel) {
  double top = 0, bottom = 0;
  for (const Point& p : points) {
    top = std::max(top, p.y);
    bottom = std::min(bottom, p.y);
  }
  Frame f = frame_for(x0, x1, bottom, top);
  f.x_whole = x_whole;
  std::string s = svg_axes(f, xlabel, ylabel);
  for (const Point& p : points) s += circle(f, p.x, p.y, "#1f77b4") + "\n";
  for (double m : marks) s += foot_mark(f, m) + "\n";
  return s + "</svg>\n";
}

// The x range of a chart's points and foot marks ([0, 1] when there are none).
std::pair<double, double> x_range(const std::vector<Point>& points,
                                  const std::vector<double>& marks) {
  bool any = false;
  double lo = 0, hi = 1;
  auto take = [&](double x) {
    lo = any ? std::min(lo, x) : x;
    hi = any ? std::max(hi, x) : x;
    any = true;
  };
  for (const Point& p : points) take(p.x);
  for (double m : marks) take(m);
  return {lo, hi};
}

// p50 / p95 / max (and mean, count) of `s` as a small table beside a chart.
std::string stats_box(const Stats& s, const std::string& unit) {
  std::string out = "<table class=\"stats\">\n";
  out += row({"count", std::to_string(s.count)});
  out += row({"p50", fixed(s.p50, 3) + " " + unit});
  out += row({"p95", fixed(s.p95, 3) + " " + unit});
  out += row({"max", fixed(s.max, 3) + " " + unit});
  out += row({"mean", fixed(s.mean, 3) + " " + unit});
  return out + "</table>\n";
}

std::string chart_with(const std::string& svg, const std::string& beside) {
  return "<div class=\"chart\">" + svg + beside + "</div>\n";
}

}  // namespace

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

// ---- sections ------------------------------------------------------------------------------

// Section 1: the seal-bag info summary of one bag.
std::string info_tables(const BagFigures& b) {
  const BagInfo& i = b.info;
  std::string files;
  for (const FileSummary& f : i.files)
    files += (files.empty() ? "" : ", ") + f.path + " (" + bytes(f.size_bytes) + ")";
  std::string s = "<table class=\"kv\">\n";
  s += row({"recorded by", std::string(side_name(b.side)) + " (" + b.side_reason + ")"});
  s += row({"files", files});
  s += row(
      {"bag size", bytes(i.bag_size_bytes) + " (" + std::to_string(i.bag_size_bytes) + " bytes)"});
  s += row({"storage", i.storage_identifier + " (schema " + std::to_string(i.schema_version) +
                           ", ros_distro " + i.ros_distro + ")"});
  s += row({"duration", fixed(static_cast<double>(i.duration_ns) / 1e9, 3) + " s"});
  s += row({"start", seal::bag::utc_time(i.start_ns, 3)});
  s += row({"end", seal::bag::utc_time(i.end_ns, 3)});
  s += row({"messages", std::to_string(i.message_count)});
  s += "</table>\n<table class=\"grid\">\n";
  s += row({"topic", "type", "count", "first s", "last s", "rate Hz", "total B", "mean B",
            "latency mean / max ms", "undecodable"},
           "th");
  for (std::size_t k = 0; k < i.topics.size(); ++k) {
    const TopicSummary& t = i.topics[k];
    const bool any = t.message_count > 0;
    auto after = [&](std::int64_t ns) {
      return any ? fixed(static_cast<double>(ns - i.start_ns) / 1e9, 3) : std::string("-");
    };
    const std::uint64_t bad = b.topics[k].undecodable;
    s += row({t.topic.name, t.topic.type, std::to_string(t.message_count), after(t.first_ns),
              after(t.last_ns), t.rate_hz ? fixed(*t.rate_hz, 3) : "-",
              std::to_string(t.total_bytes), any ? fixed(t.mean_bytes, 1) : "-",
              t.latency_mean_ms ? fixed(*t.latency_mean_ms, 3) + " / " + fixed(*t.latency_max_ms, 3)
                                : "-",
              b.topics[k].decoded ? std::to_string(bad) : "not decoded"});
  }
  return s + "</table>\n";
}

// Section 2: per topic, messages per second and (with reception times) latency over time.
std::string topic_charts(const BagFigures& b) {
  std::string s;
  const double span = static_cast<double>(b.info.duration_ns) / 1e9;
  for (const TopicFigures& t : b.topics) {
    if (t.per_bin.empty()) continue;
    s += "<h4>" + html_escape(t.name) + " <small>" + html_escape(t.type) + "</small></h4>\n";
    s += chart_with(rate_chart(t), "");
    if (!t.latency_ms.empty()) {
      s += "<p>Reception latency (reception - publication) per message:</p>\n";
      s += chart_with(scatter_chart(t.latency_ms, {}, 0, span, false,
                                    "seconds after the bag's start", "latency ms"),
                      stats_box(t.latency, "ms"));
    }
  }
  return s;
}

// Section 3: the RSU's frames against the vehicle's, per infrastructure topic.
std::string delivery_section(const std::vector<DeliveryFigures>& delivery) {
  std::string s = "<table class=\"grid\">\n";
  s += row({"topic", "sent (RSU)", "received (vehicle)", "lost", "lost share",
            "received, not in the RSU bag", "latency p50 / p95 / max ms", "undecodable"},
           "th");
  for (const DeliveryFigures& d : delivery) {
    s += row({d.topic,
              std::to_string(d.sent_frames) + " frames (" + std::to_string(d.sent_messages) +
                  " messages)",
              std::to_string(d.received_frames) + " frames (" +
                  std::to_string(d.received_messages) + " messages)",
              std::to_string(d.lost.size()), percent(d.lost_share),
              std::to_string(d.received_not_sent),
              d.latency.count ? fixed(d.latency.p50, 3) + " / " + fixed(d.latency.p95, 3) + " / " +
                                    fixed(d.latency.max, 3)
                              : "-",
              std::to_string(d.undecodable)});
  }
  s += "</table>\n";
  for (const DeliveryFigures& d : delivery) {
    s += "<h4>" + html_escape(d.topic) + "</h4>\n<p>Lost frame_index values";
    std::string list;
    for (std::size_t i = 0; i < d.lost.size() && i < 20; ++i)
      list += (i ? ", " : "") + std::to_string(d.lost[i]);
    if (d.lost.size() > 20) list += ", ... (" + std::to_string(d.lost.size() - 20) + " more)";
    s += d.lost.empty() ? ": none.</p>\n"
                        : " (" + std::to_string(d.lost.size()) + ", " + percent(d.lost_share) +
                              " of the frames sent): " + html_escape(list) + "</p>\n";
    std::vector<double> marks(d.lost.begin(), d.lost.end());
    const auto [x0, x1] = x_range(d.latency_ms, marks);
    s += "<p>Latency per frame_index: vehicle reception - RSU publication (red: lost).</p>\n";
    s += chart_with(scatter_chart(d.latency_ms, marks, x0, x1, true, "frame_index", "latency ms"),
                    stats_box(d.latency, "ms"));
  }
  return s;
}

// Section 4: the vehicle's plans: status counts, times, infrastructure use and age per tick.
std::string plan_section(const PlanFigures& p) {
  std::string models;
  for (const std::string& m : p.model_ids) models += (models.empty() ? "" : ", ") + m;
  std::string s = "<table class=\"kv\">\n";
  s += row({"bag", p.bag});
  s += row({"ticks", std::to_string(p.ticks.size())});
  s += row({"planned (status 0)", std::to_string(p.status_counts[0])});
  s += row({"fallback: last valid (status 1)", std::to_string(p.status_counts[1])});
  s += row({"fallback: stop (status 2)", std::to_string(p.status_counts[2])});
  if (p.status_other > 0) s += row({"other status", std::to_string(p.status_other)});
  s += row({"used infrastructure", percent(p.used_share) + " of the ticks"});
  s += row({"total_ms mean / p95", fixed(p.total_ms.mean, 3) + " / " + fixed(p.total_ms.p95, 3)});
  s += row({"infra_age_ms p50 / p95 (ticks that used it)",
            p.infra_age_ms.count
                ? fixed(p.infra_age_ms.p50, 3) + " / " + fixed(p.infra_age_ms.p95, 3)
                : "-"});
  s += row({"model id", models});
  if (p.undecodable > 0) s += row({"undecodable plans", std::to_string(p.undecodable)});
  s += "</table>\n";
  std::vector<Point> ages;
  std::vector<double> without;
  for (const PlanTick& t : p.ticks) {
    if (t.used_infrastructure) {
      ages.push_back({static_cast<double>(t.frame_index), t.infra_age_ms});
    } else {
      without.push_back(t.frame_index);
    }
  }
  const auto [x0, x1] = x_range(ages, without);
  s += "<p>Age of the infrastructure frame each plan used, per tick (red: a tick that used no "
       "infrastructure).</p>\n";
  s += chart_with(scatter_chart(ages, without, x0, x1, true, "tick (frame_index)", "infra age ms"),
                  stats_box(p.infra_age_ms, "ms"));
  return s;
}

constexpr const char* kStyle =
    "body{font-family:sans-serif;margin:24px;max-width:1100px;color:#222}"
    "table{border-collapse:collapse;margin:8px 0}td,th{padding:2px 8px;text-align:left;"
    "font-size:13px}table.grid td,table.grid th{border:1px solid #ccc}th{background:#eee}"
    "table.kv td:first-child{color:#555}.chart{display:flex;align-items:center;gap:16px}"
    "svg text{font-family:sans-serif;font-size:11px;fill:#333}h4 small{color:#777;"
    "font-weight:normal}.note{color:#a33}";

}  // namespace

std::string render_html(const Report& report) {
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  h += "<title>SEAL run report</title>\n<style>" + std::string(kStyle) + "</style>\n</head>\n";
  h += "<body>\n<h1>SEAL run report</h1>\n<p>Made by seal-bag report from";
  for (const BagFigures& b : report.bags)
    h.append(" ")
        .append(html_escape(b.info.folder.string()))
        .append(" (")
        .append(side_name(b.side))
        .append(")");
  h += ".</p>\n";
  for (const std::string& n : report.notes) h += "<p class=\"note\">" + html_escape(n) + "</p>\n";
  for (const BagFigures& b : report.bags) {
    h += "<h2>Bag " + html_escape(b.info.folder.string()) + "</h2>\n" + info_tables(b);
    h += "<h3>Per topic</h3>\n" + topic_charts(b);
  }
  if (!report.delivery.empty()) {
    h += "<h2>Delivery RSU &#8594; vehicle</h2>\n" + delivery_section(report.delivery);
  }
  if (report.plans) {
    h +=
        "<h2>Vehicle plans (/seal/vehicle/planned_trajectory)</h2>\n" + plan_section(*report.plans);
  }
  return h + "</body>\n</html>\n";
}

}  // namespace seal::bag::report
