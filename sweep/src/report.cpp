#include "seal/sweep/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "seal/common/files.hpp"
#include "seal/common/process.hpp"
#include "seal/sweep/analysis.hpp"

namespace seal::sweep {

namespace fs = std::filesystem;

const std::vector<PaperRow>& paper_rows() {
  // SEAL-METHOD.md "The paper's results": comm. cost [B/s], L2 at 4.5 s [m], collision at 4.5 s
  // [%].
  static const std::vector<PaperRow> rows = {
      {"V2X-VLM", 1.24e7, 0.7656, 0.0993},
      {"UniV2X", 8.09e5, 3.0398, 0.3262},
      {"CooperNaut", 8.19e7, 1.2990, 0.3404},
      {"SEAL", 1.24e7, 0.6885, 0.0851},
  };
  return rows;
}

std::string base64(const std::string& bytes) {
  static const char* kTable = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kTable[(v >> 18) & 63];
    out += kTable[(v >> 12) & 63];
    out += kTable[(v >> 6) & 63];
    out += kTable[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += kTable[(v >> 18) & 63];
    out += kTable[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += kTable[(v >> 18) & 63];
    out += kTable[(v >> 12) & 63];
    out += kTable[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kWeathers[] = {"normal", "snow", "fog"};
const char* const kL2 = "l2_at.4.5";
const char* const kCol = "col_any.4.5";
const char* const kFresh = "infra_fresh_fraction";

std::string num(double v, int prec = 3) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return "unlimited";
  char buf[64];
  if (std::abs(v) >= 1000 && std::abs(v) < 1e5 && v == std::round(v))
    std::snprintf(buf, sizeof buf, "%.0f", v);  // 2000 ms, not 2e+03 ms
  else
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
  return buf;
}

std::string fixed(double v, int prec) {
  if (std::isnan(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  return buf;
}

// A difference: "+0.070", "-0.010", "0.000".
std::string signed_fixed(double v, int prec) {
  const std::string s = fixed(v, prec);
  return std::isfinite(v) && v > 0 && s.find_first_not_of("0.") != std::string::npos ? "+" + s : s;
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string gp_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "''";
    else
      out += c;
  }
  return out + "'";
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The x axis of the curve plots.
struct XAxis {
  std::string axis;
  std::string title;  // for axis labels
  std::string unit;   // for sentences
  bool log = false;
  bool bandwidth = false;
};

std::optional<XAxis> pick_x(const SweepSpec& spec, const std::vector<PointRecord>& rows) {
  auto distinct = [&](const std::string& a) {
    std::set<double> v;
    for (const auto& r : rows) {
      const auto it = r.axis_numbers.find(a);
      if (it != r.axis_numbers.end()) v.insert(it->second);
    }
    return v;
  };
  std::vector<std::string> order = {"bandwidth_mbps", "loss", "delay_ms"};
  for (const auto& a : spec.axes) {
    if (a.find('.') != std::string::npos || a == "seed") order.push_back(a);
  }
  // The numeric axis with the most distinct values (at least 2); ties go to the earlier one.
  std::string best;
  std::set<double> v;
  for (const auto& a : order) {
    if (std::find(spec.axes.begin(), spec.axes.end(), a) == spec.axes.end()) continue;
    std::set<double> d = distinct(a);
    if (d.size() >= 2 && d.size() > v.size()) {
      best = a;
      v = std::move(d);
    }
  }
  if (!best.empty()) {
    const std::string& a = best;
    XAxis x;
    x.axis = a;
    if (a == "bandwidth_mbps") {
      x.title = "RSU->vehicle link cap [Mbit/s, scenario time]";
      x.unit = " Mbit/s";
      x.log = true;
      x.bandwidth = true;
    } else if (a == "loss") {
      x.title = "RSU->vehicle loss probability";
    } else if (a == "delay_ms") {
      x.title = "RSU->vehicle delay [ms, scenario time]";
      x.unit = " ms";
    } else {
      x.title = a;
    }
    if (!x.bandwidth && *v.begin() > 0 && *v.rbegin() / *v.begin() > 50) x.log = true;
    return x;
  }
  return std::nullopt;
}

struct Series {
  std::string label;
  std::vector<std::size_t> rows;  // ok rows, in row order
};

// Groups ok rows by the labels of every axis except `x_axis`.
std::vector<Series> group_series(const SweepSpec& spec, const std::vector<PointRecord>& rows,
                                 const std::string& x_axis) {
  std::vector<Series> out;
  std::map<std::string, std::size_t> at;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].status != "ok") continue;
    std::string label;
    for (const auto& a : spec.axes) {
      if (a == x_axis) continue;
      const auto it = rows[i].axes.find(a);
      label += (label.empty() ? "" : " / ") +
               (it == rows[i].axes.end() ? std::string("base") : it->second);
    }
    if (label.empty()) label = "all";
    if (!at.count(label)) {
      at[label] = out.size();
      out.push_back({label, {}});
    }
    out[at[label]].rows.push_back(i);
  }
  return out;
}

double xval(const PointRecord& r, const std::string& axis) {
  const auto it = r.axis_numbers.find(axis);
  return it == r.axis_numbers.end() ? kNaN : it->second;
}

Curve curve_of(const std::vector<PointRecord>& rows, const Series& s, const std::string& axis,
               const std::string& metric, double scale = 1.0) {
  Curve c;
  for (std::size_t i : s.rows) {
    const double x = xval(rows[i], axis), y = rows[i].metric(metric);
    if (std::isnan(x) || std::isnan(y)) continue;
    c.x.push_back(x);
    c.y.push_back(y * scale);
  }
  return c;
}

std::vector<std::string> weathers_present(const std::vector<PointRecord>& rows) {
  std::vector<std::string> out;
  for (const char* w : kWeathers) {
    for (const auto& r : rows) {
      if (r.metrics.count(std::string(w) + "." + kL2)) {
        out.push_back(w);
        break;
      }
    }
  }
  return out;
}

struct PlotSeries {
  std::string title;
  std::string style;  // gnuplot "with ..." clause
  std::vector<std::pair<double, double>> xy;
  std::vector<std::string> text;  // for "labels"
  // Error bars (y low, y high) per point, for "yerrorlines" / "yerrorbars" styles.
  std::vector<std::pair<double, double>> err;
};

struct PlotDef {
  std::string name;
  std::string title;
  std::string xlabel;
  std::string ylabel;
  bool logx = false;
  bool logy = false;
  std::optional<std::pair<double, double>> xrange;
  std::optional<std::pair<double, double>> yrange;
  std::vector<std::string> extra;
  std::vector<PlotSeries> series;
};

bool run_gnuplot(const std::string& gnuplot, const std::string& setup, const fs::path& script,
                 const fs::path& log) {
  seal::common::SpawnOptions o;
  o.log = log;
  try {
    return seal::common::wait_exit(
               seal::common::spawn({gnuplot, "-e", setup, script.string()}, o)) == 0;
  } catch (const std::runtime_error&) {
    return false;  // not installed or not runnable: the caller warns
  }
}

bool render(const PlotDef& p, const fs::path& dir, const std::string& gnuplot,
            std::vector<std::string>& warnings) {
  std::string dat, plot;
  int index = 0;
  for (const auto& s : p.series) {
    if (s.xy.empty()) continue;
    dat += "# " + s.title + "\n";
    for (std::size_t i = 0; i < s.xy.size(); ++i) {
      dat += num(s.xy[i].first, 10) + " " + num(s.xy[i].second, 10);
      if (i < s.err.size()) dat += " " + num(s.err[i].first, 10) + " " + num(s.err[i].second, 10);
      if (i < s.text.size()) dat += " \"" + s.text[i] + "\"";
      dat += "\n";
    }
    dat += "\n\n";
    const bool labels = s.style.rfind("labels", 0) == 0;
    plot += std::string(plot.empty() ? "plot " : ", \\\n     ") +
            gp_quote((dir / (p.name + ".dat")).string()) + " index " + std::to_string(index) +
            (labels          ? " using 1:2:3"
             : s.err.empty() ? " using 1:2"
                             : " using 1:2:3:4") +
            " with " + s.style +
            (labels || s.title.empty() ? " notitle" : " title " + gp_quote(s.title));
    ++index;
  }
  if (plot.empty()) return false;
  std::string gp = "# " + p.title + " (generated by seal-sweep; data in " + p.name + ".dat)\n";
  gp += "set title " + gp_quote(p.title) + "\nset xlabel " + gp_quote(p.xlabel) + "\nset ylabel " +
        gp_quote(p.ylabel) + "\n";
  gp += "set grid\nset key below box maxrows 4\nset pointsize 1.2\n";
  if (p.logx) gp += "set logscale x\n";
  if (p.logy) gp += "set logscale y\n";
  if (p.xrange)
    gp += "set xrange [" + num(p.xrange->first, 10) + ":" + num(p.xrange->second, 10) + "]\n";
  if (p.yrange)
    gp += "set yrange [" + num(p.yrange->first, 10) + ":" + num(p.yrange->second, 10) + "]\n";
  for (const auto& e : p.extra) gp += e + "\n";
  gp += plot + "\n";
  seal::common::write_file_atomic(dir / (p.name + ".dat"), dat);
  seal::common::write_file_atomic(dir / (p.name + ".gp"), gp);
  if (gnuplot.empty()) return false;
  const fs::path log = dir / (p.name + ".log");
  fs::remove(log);
  bool ok = true;
  const std::string font = " noenhanced font 'DejaVu Sans,10'";
  ok &= run_gnuplot(gnuplot,
                    "set terminal pngcairo size 1000,680" + font + "; set output " +
                        gp_quote((dir / (p.name + ".png")).string()),
                    dir / (p.name + ".gp"), log);
  ok &= run_gnuplot(gnuplot,
                    "set terminal svg size 1000,680 dynamic background '#ffffff'" + font +
                        "; set output " + gp_quote((dir / (p.name + ".svg")).string()),
                    dir / (p.name + ".gp"), log);
  if (!ok) warnings.push_back("gnuplot failed for " + p.name + " (see plots/" + p.name + ".log)");
  return ok;
}

const char* kStyles[] = {"linespoints lw 2 pt 7",  "linespoints lw 2 pt 5",
                         "linespoints lw 2 pt 9",  "linespoints lw 2 pt 11",
                         "linespoints lw 2 pt 13", "linespoints lw 2 pt 3",
                         "linespoints lw 2 pt 1",  "linespoints lw 2 pt 2"};
std::string style(std::size_t i) { return kStyles[i % (sizeof kStyles / sizeof kStyles[0])]; }

PlotSeries series_from(const Curve& c, const std::string& title, const std::string& st) {
  PlotSeries s;
  s.title = title;
  s.style = st;
  std::vector<std::pair<double, double>> xy;
  for (std::size_t i = 0; i < c.x.size(); ++i) xy.emplace_back(c.x[i], c.y[i]);
  std::sort(xy.begin(), xy.end());
  s.xy = xy;
  return s;
}

std::pair<double, double> x_extent(const std::vector<PointRecord>& rows, const std::string& axis) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& r : rows) {
    const double x = xval(r, axis);
    if (std::isnan(x)) continue;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  return {lo, hi};
}

// "L2 at 4.5 s (jpeg-stored / snow) falls from ..."
std::string knee_sentence(const std::string& what, const std::string& series, const Curve& c,
                          const XAxis& x, double min_distance, const std::string& unit, int prec) {
  const Knee k = find_knee(c, x.log, min_distance, std::pow(10.0, -prec) / 2.0);
  if (c.x.empty()) return "";
  double x0 = *std::min_element(c.x.begin(), c.x.end()),
         x1 = *std::max_element(c.x.begin(), c.x.end());
  const std::string who = what + (series == "all" ? "" : " (" + series + ")");
  const std::string from = fixed(k.y_first, prec) + unit + " at " + num(x0) + x.unit;
  const std::string to = fixed(k.y_last, prec) + unit + " at " + num(x1) + x.unit;
  switch (k.shape) {
    case KneeShape::kTooFewPoints:
      return who + " goes from " + from + " to " + to + " (too few points for a knee).";
    case KneeShape::kFlat:
      return who + " stays at " + fixed(k.y_first, prec) + unit + " from " + num(x0) + " to " +
             num(x1) + x.unit + ": this axis does not change it.";
    case KneeShape::kNoKnee: {
      // Where the change happens instead: the largest step between neighbouring x.
      std::vector<std::pair<double, double>> pts;
      for (std::size_t i = 0; i < c.x.size(); ++i) pts.emplace_back(c.x[i], c.y[i]);
      std::sort(pts.begin(), pts.end());
      std::size_t at = 1;
      for (std::size_t i = 1; i < pts.size(); ++i) {
        if (std::fabs(pts[i].second - pts[i - 1].second) >
            std::fabs(pts[at].second - pts[at - 1].second))
          at = i;
      }
      const double step = pts[at].second - pts[at - 1].second;
      return who + " goes from " + from + " to " + to +
             " with no knee of diminishing returns (largest distance from the chord " +
             fixed(k.distance, 2) + " < " + fixed(min_distance, 2) + "); the largest step, " +
             (step >= 0 ? "+" : "") + fixed(step, prec) + unit + ", is between " +
             num(pts[at - 1].first) + " and " + num(pts[at].first) + x.unit + ".";
    }
    case KneeShape::kKnee:
      return who + " goes from " + from + " to " + to + "; knee at " + num(k.x) + x.unit + " (" +
             fixed(k.y, prec) + unit + "): beyond it the change is only " +
             fixed(std::fabs(k.y_last - k.y), prec) + unit + " of " +
             fixed(std::fabs(k.y_last - k.y_first), prec) + unit + " in all.";
  }
  return "";
}

// Paper references on a Mbit/s axis: vertical lines + points at (comm cost, L2 at 4.5 s).
void add_paper_refs(PlotDef& p, bool l2_points) {
  std::map<double, std::string> lines;
  for (const auto& r : paper_rows()) {
    const double mbps = r.comm_bytes_per_s * 8.0 / 1e6;
    lines[mbps] += (lines[mbps].empty() ? "" : " / ") + std::string(r.method);
  }
  int i = 0;
  for (const auto& [mbps, who] : lines) {
    p.extra.push_back("set arrow from " + num(mbps, 6) + ", graph 0 to " + num(mbps, 6) +
                      ", graph 1 nohead dt 3 lc rgb '#999999'");
    p.extra.push_back("set label " + std::to_string(100 + i) + " " +
                      gp_quote("paper comm. cost " + who + " = " + num(mbps, 3) + " Mbit/s") +
                      " at " + num(mbps, 6) +
                      ", graph 0.98 right rotate by 90 offset -0.7,0 font ',8' tc rgb '#666666'");
    ++i;
  }
  if (l2_points) {
    PlotSeries s;
    s.title = "paper (DAIR-V2X): L2 at 4.5 s vs its comm. cost (raw-image bytes, not traffic)";
    s.style = "points pt 6 ps 2 lc rgb '#777777'";
    std::map<double, int> seen;
    for (const auto& r : paper_rows()) {
      const double x = r.comm_bytes_per_s * 8.0 / 1e6;
      s.xy.emplace_back(x, r.l2_45);
      const bool left = seen[x]++ % 2 == 0;
      p.extra.push_back("set label " + std::to_string(200 + i++) + " " +
                        gp_quote(std::string(r.method) + " " + fixed(r.l2_45, 2)) + " at " +
                        num(x, 6) + ", " + num(r.l2_45, 6) +
                        (left ? " right offset -1.2,0" : " left offset 1.2,0") +
                        " font ',8' tc rgb '#555555'");
    }
    p.series.push_back(s);
  }
}

// y range [0, 1.1 max] over every series and `extra` (reference lines gnuplot does not autoscale
// to).
void fit_y_from_zero(PlotDef& p, double extra) {
  double hi = std::isnan(extra) ? 0.0 : extra;
  for (const auto& s : p.series) {
    for (const auto& xy : s.xy) hi = std::max(hi, xy.second);
  }
  if (hi > 0.0) p.yrange = std::make_pair(0.0, hi * 1.1);
}

struct Built {
  std::vector<PlotDef> plots;
  std::vector<std::string> sentences;
};

// "N points: ... measured; each runs ...": the first summary sentence.
std::string count_sentence(const ReportInput& in) {
  const SweepSpec& spec = *in.spec;
  const auto& rows = in.rows;
  std::size_t ok = 0, failed = 0, pending = 0;
  for (const auto& r : rows) {
    if (r.status == "ok")
      ++ok;
    else if (r.status == "failed")
      ++failed;
    else
      ++pending;
  }
  std::string s = std::to_string(rows.size()) + " points: " + std::to_string(ok) + " measured";
  if (failed) s += ", " + std::to_string(failed) + " failed";
  if (pending) s += ", " + std::to_string(pending) + " not run yet";
  s += "; each runs " +
       (spec.base.frames > 0 ? std::to_string(spec.base.frames) : std::string("all")) +
       " planning ticks at " + num(spec.base.rate_hz) + " Hz of scenario time with time scale " +
       num(spec.base.time_scale) + " (" + num(spec.base.time_scale) + " scenario s per wall s), " +
       fixed(in.elapsed_s / 60.0, 1) + " min of seal-launch wall time in all.";
  return s;
}

// What the curve plots (metric vs the x axis) share.
struct CurveContext {
  const ReportInput& in;
  const SweepSpec& spec;
  const std::vector<PointRecord>& rows;
  const XAxis& x;
  std::vector<Series> series;
  std::pair<double, double> xr;        // x range of the points
  std::pair<double, double> xr_paper;  // widened to the paper's comm. costs on a bandwidth axis
  std::string xname;                   // plot-name token of the x axis
  std::vector<std::string> weathers;
  bool weather_axis = false;
};

CurveContext curve_context(const ReportInput& in, const XAxis& x) {
  CurveContext c{in,
                 *in.spec,
                 in.rows,
                 x,
                 group_series(*in.spec, in.rows, x.axis),
                 {},
                 {},
                 {},
                 weathers_present(in.rows),
                 false};
  c.weather_axis =
      std::find(c.spec.axes.begin(), c.spec.axes.end(), "weather") != c.spec.axes.end();
  auto [lo, hi] = x_extent(c.rows, x.axis);
  c.xr = x.log ? std::make_pair(lo / 1.6, hi * 1.6)
               : std::make_pair(lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo));
  c.xr_paper = c.xr;
  if (x.bandwidth) {
    for (const auto& r : paper_rows()) {
      c.xr_paper.first = std::min(c.xr_paper.first, r.comm_bytes_per_s * 8e-6 / 1.6);
      c.xr_paper.second = std::max(c.xr_paper.second, r.comm_bytes_per_s * 8e-6 * 1.6);
    }
  }
  c.xname = x.bandwidth ? "bandwidth" : x.axis;
  return c;
}

// A curve plot's frame: name, title, labels and x scale.
PlotDef curve_plot(const CurveContext& c, const std::string& name, const std::string& title,
                   const std::string& ylabel, const std::pair<double, double>& xrange) {
  PlotDef p;
  p.name = name;
  p.title = title;
  p.xlabel = c.x.title;
  p.ylabel = ylabel;
  p.logx = c.x.log;
  p.xrange = xrange;
  return p;
}

// The constant-velocity baseline's L2 at 4.5 s from the first measured row that has it; NaN if
// none.
double cv_l2(const std::vector<PointRecord>& rows) {
  for (const auto& r : rows) {
    if (r.status == "ok" && r.metrics.count(std::string("cv.") + kL2))
      return r.metric(std::string("cv.") + kL2);
  }
  return kNaN;
}

// L2 at 4.5 s vs x, per weather (unless weather is an axis) and series.
void add_l2_weather_plot(const CurveContext& c, Built& b) {
  PlotDef p = curve_plot(c, "l2-vs-" + c.xname + "-weather",
                         "L2 at 4.5 s (l2_at) vs " + c.xname + ", per weather" +
                             (c.series.size() > 1 ? " and series" : ""),
                         "L2 at 4.5 s [m]", c.x.bandwidth ? c.xr_paper : c.xr);
  std::size_t k = 0;
  for (const auto& s : c.series) {
    if (c.weather_axis || c.weathers.empty()) {
      const Curve curve = curve_of(c.rows, s, c.x.axis, kL2);
      p.series.push_back(series_from(curve, s.label, style(k++)));
      b.sentences.push_back(
          knee_sentence("L2 at 4.5 s", s.label, curve, c.x, c.spec.knee_min_distance, " m", 2));
    } else {
      for (const auto& w : c.weathers) {
        const Curve curve = curve_of(c.rows, s, c.x.axis, w + "." + kL2);
        const std::string label = s.label == "all" ? w : s.label + " / " + w;
        p.series.push_back(series_from(curve, label, style(k++)));
        b.sentences.push_back(
            knee_sentence("L2 at 4.5 s", label, curve, c.x, c.spec.knee_min_distance, " m", 2));
      }
    }
  }
  // Constant-velocity baseline (network-independent) as a reference line.
  const double cv = cv_l2(c.rows);
  if (!std::isnan(cv)) {
    p.extra.push_back("set arrow from graph 0, first " + num(cv, 6) + " to graph 1, first " +
                      num(cv, 6) + " nohead dt 2 lw 1.5 lc rgb '#cc6666'");
    p.extra.push_back("set label 1 " + gp_quote("constant velocity " + fixed(cv, 2) + " m") +
                      " at graph 0.01, first " + num(cv, 6) +
                      " offset 0,0.6 font ',8' tc rgb '#cc6666'");
  }
  if (c.x.bandwidth) add_paper_refs(p, true);
  fit_y_from_zero(p, cv);
  b.plots.push_back(p);
}

// L2 at 4.5 s over all weathers vs x, one curve per series (e.g. encodings).
void add_l2_series_plot(const CurveContext& c, Built& b) {
  const auto& axes = c.spec.axes;
  PlotDef p =
      curve_plot(c, "l2-vs-" + c.xname + "-encoding",
                 "L2 at 4.5 s (l2_at, all weathers) vs " + c.xname + ", per " +
                     (axes.size() == 2 ? axes[0] == c.x.axis ? axes[1] : axes[0] : "series"),
                 "L2 at 4.5 s [m]", c.x.bandwidth ? c.xr_paper : c.xr);
  std::size_t k = 0;
  for (const auto& s : c.series) {
    const Curve curve = curve_of(c.rows, s, c.x.axis, kL2);
    p.series.push_back(series_from(curve, s.label, style(k++)));
    if (!(c.weather_axis || c.weathers.empty())) {
      b.sentences.push_back(knee_sentence("L2 at 4.5 s, all weathers", s.label, curve, c.x,
                                          c.spec.knee_min_distance, " m", 2));
    }
  }
  if (c.x.bandwidth) add_paper_refs(p, true);
  fit_y_from_zero(p, kNaN);
  b.plots.push_back(p);
}

// One curve per series of `metric` (x `scale`) vs x, with a knee sentence for each.
void add_metric_plot(const CurveContext& c, PlotDef p, const std::string& what, const char* metric,
                     double scale, const std::string& unit, Built& b) {
  std::size_t k = 0;
  for (const auto& s : c.series) {
    const Curve curve = curve_of(c.rows, s, c.x.axis, metric, scale);
    p.series.push_back(series_from(curve, s.label, style(k++)));
    b.sentences.push_back(
        knee_sentence(what, s.label, curve, c.x, c.spec.knee_min_distance, unit, 2));
  }
  b.plots.push_back(p);
}

void add_collision_plot(const CurveContext& c, Built& b) {
  PlotDef p =
      curve_plot(c, "collision-vs-" + c.xname, "Collision rate at 4.5 s (col_any) vs " + c.xname,
                 "collision rate at 4.5 s [%]", c.xr);
  add_metric_plot(c, p, "Collision rate at 4.5 s", kCol, 100.0, " %", b);
}

void add_freshness_plot(const CurveContext& c, Built& b) {
  PlotDef p = curve_plot(
      c, "freshness-vs-" + c.xname,
      "Infrastructure freshness (fraction of plans with a fresh RSU frame) vs " + c.xname,
      "infra_fresh_fraction", c.xr);
  p.yrange = std::make_pair(-0.05, 1.05);
  add_metric_plot(c, p, "Infrastructure freshness", kFresh, 1.0, "", b);
}

// How far the bandwidth model's wire rate is from the link's measured one, over the points.
struct ModelError {
  std::vector<double> rel_err;
  std::string worst;
  double worst_err = -1.0;
};

// Measured points of one series on the delivered-vs-cap plot, and its model line: the series'
// median sample size through the point's link at every cap.
void add_delivered_series(const CurveContext& c, const Series& s, std::size_t k, PlotDef& p,
                          ModelError& err) {
  const auto& rows = c.rows;
  const std::string name = s.label == "all" ? std::string() : s.label + ": ";
  const Curve link = curve_of(rows, s, c.x.axis, "link_wire_mbps");
  PlotSeries ml = series_from(link, name + "link delivered (RSU egress counter)",
                              "points pt 7 ps 1.5 lc " + std::to_string(k + 1));
  for (auto& xy : ml.xy) xy.second = std::max(xy.second, 1e-6);
  p.series.push_back(ml);
  const Curve wire = curve_of(rows, s, c.x.axis, "wire_mbps");
  PlotSeries m = series_from(wire, name + "received by the vehicle (bps_wire)",
                             "points pt 4 ps 1.5 lc " + std::to_string(k + 1));
  for (auto& xy : m.xy) xy.second = std::max(xy.second, 1e-6);
  p.series.push_back(m);
  std::vector<double> sizes;
  const seal::agents::ScenarioConfig* cfg = nullptr;
  for (std::size_t i : s.rows) {
    const double sb = rows[i].metric("pred.sample_bytes");
    if (!std::isnan(sb)) sizes.push_back(sb);
    if (i < c.in.configs.size()) cfg = &c.in.configs[i];
    const double pm = rows[i].metric("pred.wire_mbps"), mm = rows[i].metric("link_wire_mbps");
    if (!std::isnan(pm) && mm > 0) {
      const double e = std::fabs(pm - mm) / mm;
      err.rel_err.push_back(e);
      if (e > err.worst_err) {
        err.worst_err = e;
        err.worst = rows[i].id;
      }
    }
  }
  if (!sizes.empty() && cfg) {
    std::sort(sizes.begin(), sizes.end());
    const double sb = sizes[sizes.size() / 2];
    PlotSeries line;
    line.title = name + "model, " + num(sb / 1e3, 3) + " kB offered per tick";
    line.style = "lines lw 1.5 lc " + std::to_string(k + 1);
    for (int i = 0; i <= 80; ++i) {
      const double cap_mbps = c.xr.first * std::pow(c.xr.second / c.xr.first, i / 80.0);
      line.xy.emplace_back(cap_mbps, std::max(predicted_wire_mbps(*cfg, sb, cap_mbps), 1e-6));
    }
    p.series.push_back(line);
  }
}

// Delivered wire rate vs the link cap (bandwidth axis only), measured and modelled.
void add_delivered_plot(const CurveContext& c, Built& b) {
  PlotDef p = curve_plot(
      c, "delivered-vs-cap",
      "Delivered RSU->vehicle wire rate vs link cap (points measured, lines: bandwidth model)",
      "delivered wire rate [Mbit/s, scenario time]", c.xr);
  p.logx = true;
  p.logy = true;
  PlotSeries cap;
  cap.title = "cap (delivered = cap)";
  cap.style = "lines dt 2 lc rgb '#999999'";
  cap.xy = {{c.xr.first, c.xr.first}, {c.xr.second, c.xr.second}};
  p.series.push_back(cap);
  ModelError err;
  std::size_t k = 0;
  for (const auto& s : c.series) add_delivered_series(c, s, k++, p, err);
  b.plots.push_back(p);
  if (!err.rel_err.empty()) {
    std::sort(err.rel_err.begin(), err.rel_err.end());
    b.sentences.push_back(
        "The bandwidth model (seal::channel::predict, offered the bytes per tick the RSU put on "
        "its link) "
        "puts the link's delivered wire rate within " +
        fixed(100.0 * err.rel_err[err.rel_err.size() / 2], 0) +
        " % of the measured one at the median point (worst " + fixed(100.0 * err.worst_err, 0) +
        " %, " + err.worst + ").");
  }
}

// Every plot of a metric against the x axis, in report order.
void add_curve_plots(const ReportInput& in, const XAxis& x, Built& b) {
  const CurveContext c = curve_context(in, x);
  add_l2_weather_plot(c, b);
  if (c.series.size() > 1) add_l2_series_plot(c, b);
  add_collision_plot(c, b);
  if (x.bandwidth) add_delivered_plot(c, b);
  add_freshness_plot(c, b);
}

// "Best encoding by L2 at 4.5 s: ..." per value of the other axes, with the runner-up margin.
void add_best_encoding(const ReportInput& in, const std::optional<XAxis>& x, Built& b) {
  const SweepSpec& spec = *in.spec;
  const auto& rows = in.rows;
  if (std::find(spec.axes.begin(), spec.axes.end(), "encoding") == spec.axes.end()) return;
  const auto groups = group_series(spec, rows, "encoding");
  std::set<std::string> encodings;
  for (const auto& r : rows) {
    if (r.axes.count("encoding")) encodings.insert(r.axes.at("encoding"));
  }
  if (encodings.size() <= 1) return;
  std::string s = "Best encoding by L2 at 4.5 s";
  std::vector<std::string> parts;
  for (const auto& g : groups) {
    std::vector<double> l2;
    for (std::size_t i : g.rows) l2.push_back(rows[i].metric(kL2));
    const auto best = argmin(l2);
    if (!best) continue;
    const auto& r = rows[g.rows[*best]];
    std::string part =
        (g.label == "all"
             ? std::string()
             : g.label + (x && x->bandwidth && spec.axes.size() == 2 ? " Mbit/s" : "") + ": ") +
        r.axes.at("encoding") + " (" + fixed(l2[*best], 2) + " m";
    if (!std::isnan(r.metric("wire_mbps")))
      part += ", " + num(r.metric("wire_mbps")) + " Mbit/s on the wire";
    part += ")";
    if (g.rows.size() > 1) {
      // Runner-up margin.
      double second = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < l2.size(); ++j) {
        if (j != *best && !std::isnan(l2[j])) second = std::min(second, l2[j]);
      }
      if (std::isfinite(second)) part += " by " + fixed(second - l2[*best], 2) + " m";
    }
    parts.push_back(part);
  }
  for (std::size_t i = 0; i < parts.size(); ++i) s += (i == 0 ? ": " : "; ") + parts[i];
  if (!parts.empty()) b.sentences.push_back(s + ".");
}

// Measured points of the Pareto plot: those with image bits on the wire, and those without.
struct ParetoPoints {
  std::vector<double> cost, err;
  std::vector<std::size_t> idx;        // row of each (cost, err)
  std::vector<std::size_t> zero_bits;  // rows with no wire rate
};

ParetoPoints pareto_points(const std::vector<PointRecord>& rows) {
  ParetoPoints pts;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].status != "ok" || std::isnan(rows[i].metric(kL2))) continue;
    const double w = rows[i].metric("wire_mbps");
    if (std::isnan(w) || w <= 0) {
      pts.zero_bits.push_back(i);
      continue;
    }
    pts.idx.push_back(i);
    pts.cost.push_back(w);
    pts.err.push_back(rows[i].metric(kL2));
  }
  return pts;
}

// Labels of the Pareto plot's points.
PlotSeries pareto_labels(const std::vector<PointRecord>& rows, const ParetoPoints& pts) {
  PlotSeries labels;
  labels.style = "labels offset 0.8,0.6 left font ',8'";
  for (std::size_t k = 0; k < pts.idx.size(); ++k) {
    // Points that coincide on the plot (within 10 % in rate, 2 mm in L2; e.g. one encoding at
    // several caps above its rate) share one label naming them all; separate labels would
    // print over each other.
    auto same =
        std::find_if(labels.xy.begin(), labels.xy.end(), [&](const std::pair<double, double>& q) {
          return std::abs(std::log(pts.cost[k] / q.first)) < 0.1 &&
                 std::abs(pts.err[k] - q.second) <= 0.002;
        });
    if (same != labels.xy.end()) {
      labels.text[static_cast<std::size_t>(same - labels.xy.begin())] += ", " + rows[pts.idx[k]].id;
      continue;
    }
    labels.xy.emplace_back(pts.cost[k], pts.err[k]);
    labels.text.push_back(rows[pts.idx[k]].id);
  }
  return labels;
}

// Pareto front: L2 vs measured wire rate.
void add_pareto_plot(const std::vector<PointRecord>& rows, Built& b) {
  const ParetoPoints pts = pareto_points(rows);
  if (pts.idx.size() + pts.zero_bits.size() < 2) return;
  const auto front = pareto_front(pts.cost, pts.err);
  PlotDef p;
  p.name = "pareto-l2-vs-bits";
  p.title =
      "Accuracy vs bits: L2 at 4.5 s vs measured RSU->vehicle wire rate (front: non-dominated "
      "points)";
  p.xlabel = "measured wire rate [Mbit/s, scenario time]";
  p.ylabel = "L2 at 4.5 s [m]";
  p.logx = true;
  PlotSeries all, fr;
  all.title = "points";
  all.style = "points pt 7 ps 1.3 lc rgb '#4477aa'";
  fr.title = "Pareto front";
  fr.style = "linespoints lw 2 pt 7 ps 1.6 lc rgb '#cc3311'";
  for (std::size_t k = 0; k < pts.idx.size(); ++k) all.xy.emplace_back(pts.cost[k], pts.err[k]);
  std::string sentence =
      "Accuracy-vs-bits Pareto front (L2 at 4.5 s against measured wire Mbit/s): ";
  for (std::size_t k = 0; k < front.size(); ++k) {
    fr.xy.emplace_back(pts.cost[front[k]], pts.err[front[k]]);
    sentence += (k ? ", " : "") + rows[pts.idx[front[k]]].id + " (" + num(pts.cost[front[k]]) +
                " Mbit/s, " + fixed(pts.err[front[k]], 2) + " m)";
  }
  std::sort(fr.xy.begin(), fr.xy.end());
  p.series = {all, fr, pareto_labels(rows, pts)};
  int lab = 10;
  for (std::size_t i : pts.zero_bits) {
    const double y = rows[i].metric(kL2);
    p.extra.push_back("set arrow from graph 0, first " + num(y, 6) + " to graph 1, first " +
                      num(y, 6) + " nohead dt 2 lc rgb '#228833'");
    p.extra.push_back("set label " + std::to_string(lab++) + " " +
                      gp_quote(rows[i].id + " (no image bits) " + fixed(y, 2) + " m") +
                      " at graph 0.01, first " + num(y, 6) +
                      " offset 0,0.6 font ',8' tc rgb '#228833'");
    sentence += "; " + rows[i].id + " sends no image bits (" + fixed(y, 2) + " m)";
  }
  if (pts.idx.empty()) return;
  add_paper_refs(p, false);
  double lo = *std::min_element(pts.cost.begin(), pts.cost.end()),
         hi = *std::max_element(pts.cost.begin(), pts.cost.end());
  for (const auto& r : paper_rows()) hi = std::max(hi, r.comm_bytes_per_s * 8e-6);
  p.xrange = std::make_pair(lo / 2.0, hi * 2.0);
  b.plots.push_back(p);
  b.sentences.push_back(sentence + ".");
}

// The paper's comm. costs converted, beside the measured wire rate of the point with the largest
// cap.
std::string paper_reference_sentence(const std::vector<PointRecord>& rows) {
  double best_w = kNaN, best_cap = kNaN;
  std::string at;
  for (const auto& r : rows) {
    if (r.status != "ok") continue;
    const double w = r.metric("wire_mbps");
    if (!std::isnan(w) && (std::isnan(best_w) || r.metric("cap_mbps") >= best_cap)) {
      best_w = w;
      best_cap = r.metric("cap_mbps");
      at = r.id;
    }
  }
  std::string s =
      "For reference, the paper's comm. cost counts raw infrastructure image bytes (s^2*W*H*C*f, "
      "not traffic): ";
  bool first = true;
  for (const auto& r : paper_rows()) {
    s += (first ? "" : ", ") + std::string(r.method) + " " + num(r.comm_bytes_per_s) +
         " B/s = " + num(r.comm_bytes_per_s * 8e-6) + " Mbit/s";
    first = false;
  }
  if (!std::isnan(best_w))
    s += "; here the RSU stream of " + at + " measured " + num(best_w) + " Mbit/s on the wire";
  return s + ".";
}

// ---- Closed-loop sweeps: rows with a results.json closed_loop block (cl.* columns) ----

constexpr double kInfraShare = 0.9;  // the infra_used_share the summary looks for per series

bool is_closed_loop(const std::vector<PointRecord>& rows) {
  for (const auto& r : rows) {
    const auto it = r.metrics.lower_bound("cl.");
    if (it != r.metrics.end() && it->first.rfind("cl.", 0) == 0) return true;
  }
  return false;
}

// The vehicle's arm of a row: the arm other than the expert with closed-loop figures
// ("planner", "vehicle-only", or either with "+safety" / "+cooperative-safety"; not the paired
// differences cl.paired.* or cl.diff.*); "" when none.
std::string vehicle_arm(const PointRecord& r) {
  const std::string suffix = ".collision_rate.mean";
  for (auto it = r.metrics.lower_bound("cl."); it != r.metrics.end(); ++it) {
    const std::string& k = it->first;
    if (k.rfind("cl.", 0) != 0) break;
    if (k.size() <= 3 + suffix.size() || k.compare(k.size() - suffix.size(), suffix.size(), suffix))
      continue;
    const std::string arm = k.substr(3, k.size() - 3 - suffix.size());
    if (arm != "expert" && arm != "paired" && arm.find('.') == std::string::npos) return arm;
  }
  return "";
}

// Whether any measured row planned with RSU object lists (cl.objects_used > 0).
bool uses_objects(const std::vector<PointRecord>& rows) {
  return std::any_of(rows.begin(), rows.end(),
                     [](const PointRecord& r) { return r.metric("cl.objects_used") > 0; });
}

// A closed-loop figure with its 95 % bootstrap interval.
struct Estimate {
  double mean = kNaN, lo = kNaN, hi = kNaN;
  [[nodiscard]] bool valid() const { return std::isfinite(mean); }
  [[nodiscard]] bool disjoint(const Estimate& o) const {
    return std::isfinite(lo) && std::isfinite(hi) && std::isfinite(o.lo) && std::isfinite(o.hi) &&
           (hi < o.lo || o.hi < lo);
  }
  [[nodiscard]] std::string str() const {
    return fixed(mean, 2) + " [" + fixed(lo, 2) + ", " + fixed(hi, 2) + "]";
  }
};

Estimate estimate(const PointRecord& r, const std::string& arm, const std::string& metric) {
  const std::string k = "cl." + arm + "." + metric;
  return {r.metric(k + ".mean"), r.metric(k + ".lo"), r.metric(k + ".hi")};
}

// Measured closed-loop rows: series along the x axis (grouped by the other axes the row sets)
// and the points without an x value (e.g. a vehicle-only or a loss point beside a cap axis).
struct ClContext {
  const ReportInput& in;
  std::optional<XAxis> x;
  std::vector<Series> series;
  std::vector<std::size_t> off_axis;
  std::vector<std::size_t> all;  // every measured row with closed-loop figures, in order
  std::pair<double, double> xr;
};

ClContext cl_context(const ReportInput& in, const std::optional<XAxis>& x) {
  ClContext c{in, x, {}, {}, {}, {}};
  std::map<std::string, std::size_t> at;
  for (std::size_t i = 0; i < in.rows.size(); ++i) {
    const PointRecord& r = in.rows[i];
    if (r.status != "ok" || vehicle_arm(r).empty()) continue;
    c.all.push_back(i);
    if (!x || std::isnan(xval(r, x->axis))) {
      c.off_axis.push_back(i);
      continue;
    }
    std::string label;
    for (const auto& a : in.spec->axes) {
      if (a != x->axis && r.axes.count(a))
        label += (label.empty() ? "" : ", ") + a + " " + r.axes.at(a);
    }
    if (label.empty()) label = vehicle_arm(r);
    if (!at.count(label)) {
      at[label] = c.series.size();
      c.series.push_back({label, {}});
    }
    c.series[at[label]].rows.push_back(i);
  }
  if (x) {
    const auto [lo, hi] = x_extent(in.rows, x->axis);
    c.xr = x->log ? std::make_pair(lo / 1.6, hi * 1.6)
                  : std::make_pair(lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo));
  }
  return c;
}

// A horizontal reference line with its label at the left edge.
void add_hline(PlotDef& p, int label_id, double y, const std::string& text,
               const std::string& color) {
  p.extra.push_back("set arrow from graph 0, first " + num(y, 6) + " to graph 1, first " +
                    num(y, 6) + " nohead dt 2 lw 1.5 lc rgb '" + color + "'");
  p.extra.push_back("set label " + std::to_string(label_id) + " " + gp_quote(text) +
                    " at graph 0.01, first " + num(y, 6) + " offset 0,0.6 font ',8' tc rgb '" +
                    color + "'");
}

// The expert's figure averaged over the measured points (it drives the same worlds at every
// point without the network, so the per-point values agree unless the worlds differ).
Estimate expert_mean(const ClContext& c, const std::string& metric, double* spread = nullptr) {
  Estimate e{0.0, 0.0, 0.0};
  double lo_mean = kNaN, hi_mean = kNaN;
  int n = 0;
  for (std::size_t i : c.all) {
    const Estimate v = estimate(c.in.rows[i], "expert", metric);
    if (!v.valid()) continue;
    e.mean += v.mean;
    e.lo += v.lo;
    e.hi += v.hi;
    lo_mean = std::isnan(lo_mean) ? v.mean : std::min(lo_mean, v.mean);
    hi_mean = std::isnan(hi_mean) ? v.mean : std::max(hi_mean, v.mean);
    ++n;
  }
  if (spread) *spread = n ? hi_mean - lo_mean : kNaN;
  if (n == 0) return {};
  return {e.mean / n, e.lo / n, e.hi / n};
}

// `metric` of the vehicle's arm vs x with its 95 % intervals as error bars, one curve per series;
// the expert (mean over the points) and off-axis vehicle-only points as reference lines.
void add_cl_interval_plot(const ClContext& c, const std::string& metric, const std::string& what,
                          const std::string& name, Built& b) {
  const XAxis& x = *c.x;
  PlotDef p;
  p.name = name + "-vs-" + (x.bandwidth ? std::string("bandwidth") : x.axis);
  p.title = what + " (95 % bootstrap intervals over episodes) vs " +
            (x.bandwidth ? std::string("link cap") : x.axis);
  p.xlabel = x.title;
  p.ylabel = what;
  p.logx = x.log;
  p.xrange = c.xr;
  double top = 0.0;
  std::size_t k = 0;
  for (const auto& s : c.series) {
    std::vector<std::pair<double, Estimate>> pts;
    for (std::size_t i : s.rows) {
      const Estimate e = estimate(c.in.rows[i], vehicle_arm(c.in.rows[i]), metric);
      if (e.valid()) pts.emplace_back(xval(c.in.rows[i], x.axis), e);
    }
    std::sort(pts.begin(), pts.end(),
              [](const auto& p1, const auto& p2) { return p1.first < p2.first; });
    PlotSeries ps;
    ps.title = s.label;
    ps.style = "yerrorlines lw 2 pt 7 ps 1.2 lc " + std::to_string(++k);
    for (const auto& [xv, e] : pts) {
      ps.xy.emplace_back(xv, e.mean);
      ps.err.emplace_back(std::isfinite(e.lo) ? e.lo : e.mean, std::isfinite(e.hi) ? e.hi : e.mean);
      top = std::max(top, ps.err.back().second);
    }
    p.series.push_back(ps);
  }
  const Estimate ex = expert_mean(c, metric);
  if (ex.valid()) {
    add_hline(p, 1, ex.mean, "expert (mean over the points) " + ex.str(), "#cc6666");
    top = std::max(top, ex.mean);
  }
  // Off-axis points of another arm than the curves' (vehicle-only beside the planner, the
  // vehicle's own safety layer beside the cooperative one) are reference lines.
  std::set<std::string> curve_arms;
  for (const auto& s : c.series)
    for (std::size_t i : s.rows) curve_arms.insert(vehicle_arm(c.in.rows[i]));
  int label = 2;
  for (std::size_t i : c.off_axis) {
    const PointRecord& r = c.in.rows[i];
    const std::string arm = vehicle_arm(r);
    if (curve_arms.count(arm)) continue;
    const Estimate e = estimate(r, arm, metric);
    if (!e.valid()) continue;
    add_hline(p, label++, e.mean, arm + " (" + r.id + ") " + e.str(), "#228833");
    top = std::max(top, e.mean);
  }
  const double ymax = std::max(0.05, top * 1.15);
  p.yrange = std::make_pair(-0.02 * ymax, ymax);  // a reference line at 0 stays visible
  b.plots.push_back(p);
}

// Share of plans made with an RSU frame (cl.infra_used_share) or object list
// (cl.objects_used_share) vs x, per series.
void add_cl_share_plot(const ClContext& c, const std::string& column, const std::string& name,
                       const std::string& what, Built& b) {
  const XAxis& x = *c.x;
  PlotDef p;
  p.name = name + "-vs-" + (x.bandwidth ? std::string("bandwidth") : x.axis);
  p.title = "Share of plans made with " + what + " (" + column + ") vs " +
            (x.bandwidth ? std::string("link cap") : x.axis);
  p.xlabel = x.title;
  p.ylabel = column.substr(3);
  p.logx = x.log;
  p.xrange = c.xr;
  p.yrange = std::make_pair(-0.05, 1.05);
  std::size_t k = 0;
  for (const auto& s : c.series)
    p.series.push_back(series_from(curve_of(c.in.rows, s, x.axis, column), s.label, style(k++)));
  b.plots.push_back(p);
}

// "... the smallest cap at which infra_used_share >= 0.9 is 2 Mbit/s (0.95) ..." per series.
std::string infra_share_sentence(const ClContext& c, const Series& s, const std::string& column,
                                 const std::string& what) {
  const XAxis& x = *c.x;
  const Curve cv = curve_of(c.in.rows, s, x.axis, column);
  if (cv.x.empty()) return "";
  std::vector<std::pair<double, double>> pts;
  for (std::size_t i = 0; i < cv.x.size(); ++i) pts.emplace_back(cv.x[i], cv.y[i]);
  std::sort(pts.begin(), pts.end());
  const std::string xw = x.bandwidth ? "cap" : x.axis;
  std::string out = "Plans made with " + what + " (" + column.substr(3) +
                    (c.series.size() > 1 ? ", " + s.label : std::string()) +
                    "): " + fixed(pts.front().second, 2) + " at " + num(pts.front().first) +
                    x.unit + " to " + fixed(pts.back().second, 2) + " at " + num(pts.back().first) +
                    x.unit;
  const auto first =
      std::find_if(pts.begin(), pts.end(), [](const auto& q) { return q.second >= kInfraShare; });
  if (first == pts.end()) {
    const auto best = std::max_element(
        pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    return out + "; it never reaches " + fixed(kInfraShare, 1) + " (at most " +
           fixed(best->second, 2) + ", at " + num(best->first) + x.unit + ").";
  }
  out += "; the smallest " + xw + " at which it is >= " + fixed(kInfraShare, 1) + " is " +
         num(first->first) + x.unit + " (" + fixed(first->second, 2) + ")";
  const auto below =
      std::find_if(first, pts.end(), [](const auto& q) { return q.second < kInfraShare; });
  if (below != pts.end())
    out += ", but it is below again at " + num(below->first) + x.unit + " (" +
           fixed(below->second, 2) + ")";
  return out + ".";
}

// Range of `metric` over every measured point and which pairs' 95 % intervals are disjoint.
std::string interval_sentence(const ClContext& c, const std::string& metric,
                              const std::string& what) {
  std::vector<std::pair<std::size_t, Estimate>> pts;
  for (std::size_t i : c.all) {
    const Estimate e = estimate(c.in.rows[i], vehicle_arm(c.in.rows[i]), metric);
    if (e.valid()) pts.emplace_back(i, e);
  }
  if (pts.empty()) return "";
  const auto by_mean = [](const auto& a, const auto& b) { return a.second.mean < b.second.mean; };
  const auto lo = std::min_element(pts.begin(), pts.end(), by_mean);
  const auto hi = std::max_element(pts.begin(), pts.end(), by_mean);
  const auto& rows = c.in.rows;
  std::string s = what + " of the vehicle's arm (95 % intervals over episodes): from " +
                  lo->second.str() + " (" + rows[lo->first].id + ") to " + hi->second.str() + " (" +
                  rows[hi->first].id + ")";
  if (pts.size() < 2) return s + "; one point, nothing to compare.";
  std::vector<std::string> pairs;
  for (std::size_t a = 0; a < pts.size(); ++a) {
    for (std::size_t b2 = a + 1; b2 < pts.size(); ++b2) {
      if (pts[a].second.disjoint(pts[b2].second))
        pairs.push_back(rows[pts[a].first].id + " " + pts[a].second.str() + " vs " +
                        rows[pts[b2].first].id + " " + pts[b2].second.str());
    }
  }
  if (pairs.empty()) return s + "; no point differs beyond its interval.";
  s += "; disjoint intervals (" + std::to_string(pairs.size()) + " pair" +
       (pairs.size() > 1 ? "s" : "") + "): ";
  for (std::size_t k = 0; k < pairs.size() && k < 4; ++k) s += (k ? "; " : "") + pairs[k];
  if (pairs.size() > 4) s += "; and " + std::to_string(pairs.size() - 4) + " more";
  return s + ".";
}

// "Paired over the same worlds, minus <baseline>: ..." with the points whose interval excludes 0.
std::string paired_sentence(const ClContext& c) {
  if (c.in.paired_baseline.empty()) return "";
  std::string s = "Collision rate minus " + c.in.paired_baseline +
                  "'s, paired over the worlds both played (95 % bootstrap over episodes)";
  std::vector<std::string> beyond;
  bool first = true;
  for (std::size_t i : c.all) {
    const PointRecord& r = c.in.rows[i];
    if (r.id == c.in.paired_baseline) continue;
    const Estimate e = estimate(r, "paired", "collision_rate");
    if (!e.valid()) continue;
    s += (first ? ": " : "; ") + r.id + " " + signed_fixed(e.mean, 3) + " [" +
         signed_fixed(e.lo, 3) + ", " + signed_fixed(e.hi, 3) + "]";
    first = false;
    if (e.lo > 0 || e.hi < 0) beyond.push_back(r.id);
  }
  if (first) return "";
  s += beyond.empty() ? "; no interval excludes 0" : "; excluding 0: ";
  for (std::size_t k = 0; k < beyond.size(); ++k) s += (k ? ", " : "") + beyond[k];
  return s + ".";
}

// "N points: ...; each plays E episodes of D s ...": the first sentence of a closed-loop report.
std::string cl_count_sentence(const ClContext& c) {
  const auto& rows = c.in.rows;
  std::size_t failed = 0, pending = 0;
  for (const auto& r : rows) {
    if (r.status == "failed")
      ++failed;
    else if (r.status != "ok")
      ++pending;
  }
  std::string s =
      std::to_string(rows.size()) + " points: " + std::to_string(c.all.size()) + " measured";
  if (failed) s += ", " + std::to_string(failed) + " failed";
  if (pending) s += ", " + std::to_string(pending) + " not run yet";
  if (!c.all.empty()) {
    const PointRecord& r = rows[c.all.front()];
    const auto& cl = c.in.spec->base.closed_loop;
    s += "; each plays " + fixed(r.metric("cl.episodes_planned"), 0) + " closed-loop episodes of " +
         num(r.metric("cl.duration_s")) + " s planning at " + num(r.metric("cl.plan_hz")) + " Hz" +
         (cl ? " (" + cl->clock + " clock)" : std::string());
  }
  return s + ", " + fixed(c.in.elapsed_s / 60.0, 1) + " min of seal-launch wall time in all.";
}

// The points without an x value (vehicle-only, loss, delay, ...), each in one clause.
std::string off_axis_sentence(const ClContext& c) {
  if (c.off_axis.empty()) return "";
  std::string s = c.x ? "Points off the " + c.x->axis + " axis" : std::string("Points");
  for (std::size_t k = 0; k < c.off_axis.size(); ++k) {
    const PointRecord& r = c.in.rows[c.off_axis[k]];
    const std::string arm = vehicle_arm(r);
    s += (k ? "; " : ": ") + r.id + " (" + arm + "): collision rate " +
         estimate(r, arm, "collision_rate").str() + ", score " + estimate(r, arm, "score").str() +
         ", RSU frame in " + fixed(r.metric("cl.infra_used_share"), 2) + " of plans";
    if (r.metric("cl.objects_used") > 0)
      s += ", RSU object list in " + fixed(r.metric("cl.objects_used_share"), 2);
  }
  return s + ".";
}

// The expert's figures, and timed-out plans / incomplete runs.
void cl_reference_sentences(const ClContext& c, Built& b) {
  double spread = kNaN;
  const Estimate col = expert_mean(c, "collision_rate", &spread);
  if (col.valid()) {
    const Estimate score = expert_mean(c, "score");
    b.sentences.push_back(
        "Expert reference (the privileged expert on the same worlds, no network; mean over the " +
        std::to_string(c.all.size()) + " points): collision rate " + col.str() + ", score " +
        score.str() +
        (spread > 1e-9 ? " (its per-point collision rates differ by " + fixed(spread, 2) +
                             ": the points did not play the same worlds)"
                       : std::string()) +
        ".");
  }
  std::string late, incomplete;
  double timeouts = 0, plans = 0;
  for (std::size_t i : c.all) {
    const PointRecord& r = c.in.rows[i];
    const double t = r.metric("cl.timeouts");
    if (t > 0) {
      late += (late.empty() ? "" : ", ") + r.id + " " + fixed(t, 0);
      timeouts += t;
    }
    if (!std::isnan(r.metric("cl.plans"))) plans += r.metric("cl.plans");
    if (r.metric("cl.complete") == 0.0)
      incomplete += (incomplete.empty() ? "" : ", ") + r.id + " (" +
                    fixed(r.metric("cl.episodes_done"), 0) + " of " +
                    fixed(r.metric("cl.episodes_planned"), 0) + " episodes)";
  }
  b.sentences.push_back(timeouts > 0
                            ? fixed(timeouts, 0) + " of " + fixed(plans, 0) +
                                  " plans did not arrive within plan_timeout_s (" + late + ")."
                            : "No plan timed out (" + fixed(plans, 0) + " plans).");
  if (!incomplete.empty()) b.sentences.push_back("Incomplete runs: " + incomplete + ".");
}

// A closed-loop sweep's plots and sentences.
Built build_closed_loop(const ReportInput& in) {
  Built b;
  const ClContext c = cl_context(in, pick_x(*in.spec, in.rows));
  b.sentences.push_back(cl_count_sentence(c));
  if (c.x && !c.series.empty()) {
    add_cl_interval_plot(c, "collision_rate", "collision rate", "cl-collision", b);
    add_cl_interval_plot(c, "score", "score", "cl-score", b);
    add_cl_share_plot(c, "cl.infra_used_share", "cl-infra-used", "an RSU frame", b);
    if (uses_objects(in.rows))
      add_cl_share_plot(c, "cl.objects_used_share", "cl-objects-used", "an RSU object list", b);
    // With object lists, a series that never used an RSU frame says only how many had a list.
    const bool objects = uses_objects(in.rows);
    for (const auto& s : c.series) {
      const Curve frames = curve_of(in.rows, s, c.x->axis, "cl.infra_used_share");
      if (!objects || std::any_of(frames.y.begin(), frames.y.end(), [](double v) { return v > 0; }))
        b.sentences.push_back(infra_share_sentence(c, s, "cl.infra_used_share", "an RSU frame"));
      if (objects)
        b.sentences.push_back(
            infra_share_sentence(c, s, "cl.objects_used_share", "an RSU object list"));
    }
  }
  b.sentences.push_back(interval_sentence(c, "collision_rate", "Collision rate"));
  b.sentences.push_back(interval_sentence(c, "score", "Score"));
  b.sentences.push_back(paired_sentence(c));
  b.sentences.push_back(off_axis_sentence(c));
  cl_reference_sentences(c, b);
  return b;
}

// The closed-loop points table: the vehicle's arm with intervals, the wire, the expert.
std::string cl_table(const ReportInput& in) {
  const SweepSpec& spec = *in.spec;
  std::string t = "| point |", sep = "|---|";
  for (const auto& a : spec.axes) {
    t += " " + a + " |";
    sep += "---|";
  }
  const bool objects = uses_objects(in.rows);
  t += " arm | episodes | collision rate [95 %] | score [95 %] | progress ratio [95 %] | infra "
       "used share | infra age mean [ms] |";
  if (objects) t += " objects used share | objects age mean [ms] |";
  const bool paired = !in.paired_baseline.empty();
  if (paired) t += " collision rate minus " + in.paired_baseline + " (paired) [95 %] |";
  t += " timeouts | expert collision rate | expert score | closed-loop wall [s] | status |\n";
  t += sep + "---|---|---|---|---|---|---|---|---|---|---|---|" + (objects ? "---|---|" : "") +
       (paired ? "---|" : "") + "\n";
  for (const auto& r : in.rows) {
    const std::string arm = vehicle_arm(r);
    t += "| " + r.id + " |";
    for (const auto& a : spec.axes)
      t += " " + (r.axes.count(a) ? r.axes.at(a) : std::string("-")) + " |";
    t += " " + (arm.empty() ? std::string("-") : arm) + " | " +
         fixed(r.metric("cl.episodes_done"), 0) + " |";
    for (const char* m : {"collision_rate", "score", "progress_ratio"}) {
      t += ' ';  // appended piece by piece: GCC 12 warns (-Wrestrict) on " " + string here
      t += arm.empty() ? std::string("-") : estimate(r, arm, m).str();
      t += " |";
    }
    t += " " + fixed(r.metric("cl.infra_used_share"), 2) + " | " +
         fixed(r.metric("cl.infra_age_ms_mean"), 0) + " |";
    if (objects)
      t += " " + fixed(r.metric("cl.objects_used_share"), 2) + " | " +
           fixed(r.metric("cl.objects_age_ms_mean"), 0) + " |";
    if (paired) {
      const Estimate d = estimate(r, "paired", "collision_rate");
      t += ' ';
      t += d.valid() ? signed_fixed(d.mean, 3) + " [" + signed_fixed(d.lo, 3) + ", " +
                           signed_fixed(d.hi, 3) + "]"
                     : std::string("-");
      t += " |";
    }
    t += " " + fixed(r.metric("cl.timeouts"), 0) + " | " +
         fixed(r.metric("cl.expert.collision_rate.mean"), 2) + " | " +
         fixed(r.metric("cl.expert.score.mean"), 2) + " | " +
         fixed(r.metric("cl.timing.wall_s"), 1) + " | " + r.status +
         (r.exit_code > 0 ? " (exit " + std::to_string(r.exit_code) + ")" : "") + " |\n";
  }
  return t;
}

std::string cl_details(const ReportInput& in) {
  const SweepSpec& spec = *in.spec;
  std::string d = "- sweep file: `" + spec.file.string() + "`; base scenario: `" +
                  spec.scenario.string() + "`\n- applied to every point (`set`): ";
  if (spec.set.empty()) d += "nothing";
  for (std::size_t i = 0; i < spec.set.size(); ++i)
    d += (i ? ", " : "") + std::string("`") + spec.set[i] + "`";
  d += "\n- closed loop over DDS (docs/closed-loop.md, \"Over DDS\"): seal-world plays the same "
       "generated worlds at every point (same world_seed) with seal-vehicle as the planner and "
       "seal-rsu sending the RSU camera through the shim on the RSU->vehicle link; the expert "
       "drives the same worlds in the world process, without the network.\n";
  d += "- figures are the vehicle's arm (`planner`, or `vehicle-only` when it used no RSU view; "
       "`+safety` / `+cooperative-safety` with the safety layer on its own / also the RSU's "
       "objects) with 95 % percentile-bootstrap intervals over episodes; infra used share = plans "
       "made with an RSU frame / plans (results.json closed_loop.wire); objects used share = "
       "plans made with an RSU object list / plans (the vehicle's plans.csv).\n";
  const auto& cl = spec.base.closed_loop;
  if (cl && cl->clock == "realtime")
    d += "- realtime clock: the world steps at time_scale and never waits; caps, delays and loss "
         "act in scenario time, a plan that comes back late is followed late, and the vehicle "
         "uses an RSU frame or object list no older than vehicle.staleness_ms of scenario time; "
         "realtime runs depend on the machine's timing.\n";
  else
    d += "- lockstep clock: the world waits for each plan, so a cap or a delay costs wall time; a "
         "frame is late when it arrives more than vehicle.wait_ms of wall time after the "
         "observation, stale when older than vehicle.staleness_ms of scenario time.\n";
  d += "- every point's run folder (results.json, episodes.csv, plans.csv, logs, resolved.yaml) "
       "is under `runs/<point>/`; all columns (cl.*) are in `points.csv` / `points.json`.\n";
  return d;
}

// The report's plots and summary sentences, in report order.
Built build(const ReportInput& in) {
  Built b;
  if (is_closed_loop(in.rows)) return build_closed_loop(in);
  b.sentences.push_back(count_sentence(in));
  const auto x = pick_x(*in.spec, in.rows);
  if (x) add_curve_plots(in, *x, b);
  add_best_encoding(in, x, b);
  add_pareto_plot(in.rows, b);
  b.sentences.push_back(paper_reference_sentence(in.rows));
  return b;
}

std::string md_table(const ReportInput& in) {
  const SweepSpec& spec = *in.spec;
  std::string t = "| point |";
  std::string sep = "|---|";
  for (const auto& a : spec.axes) {
    t += " " + a + " |";
    sep += "---|";
  }
  t += " L2 2.5/3.5/4.5 s [m] (l2_at) | L2 avg 4.5 s [m] | collision 4.5 s [%] | wire Mbit/s "
       "measured (vehicle) | link wire Mbit/s | link wire Mbit/s model | payload Mbit/s | infra "
       "fresh | infra age p50 [ms] | ticks | status |\n";
  sep += "---|---|---|---|---|---|---|---|---|---|---|\n";
  t += sep;
  for (const auto& r : in.rows) {
    t += "| " + r.id + " |";
    for (const auto& a : spec.axes)
      t += " " + (r.axes.count(a) ? r.axes.at(a) : std::string("-")) + " |";
    t += " " + fixed(r.metric("l2_at.2.5"), 3) + " / " + fixed(r.metric("l2_at.3.5"), 3) + " / " +
         fixed(r.metric("l2_at.4.5"), 3) + " |";
    t += " " + fixed(r.metric("l2_avg.4.5"), 3) + " | " +
         fixed(100.0 * r.metric("col_any.4.5"), 2) + " |";
    t += " " + num(r.metric("wire_mbps")) + " | " + num(r.metric("link_wire_mbps")) + " | " +
         num(r.metric("pred.wire_mbps")) + " | " + num(r.metric("payload_mbps")) + " |";
    t += " " + fixed(r.metric("infra_fresh_fraction"), 2) + " | " +
         fixed(r.metric("infra_age_ms.p50"), 0) + " |";
    t +=
        " " +
        (std::isnan(r.metric("run.ticks_planned")) ? std::string("-")
                                                   : fixed(r.metric("run.ticks_planned"), 0) + "/" +
                                                         fixed(r.metric("run.ticks_expected"), 0)) +
        " | " + r.status + (r.exit_code > 0 ? " (exit " + std::to_string(r.exit_code) + ")" : "") +
        " |\n";
  }
  return t;
}

std::string weather_table(const ReportInput& in) {
  const auto ws = weathers_present(in.rows);
  if (ws.empty()) return "";
  std::string t = "| point |";
  std::string sep = "|---|";
  for (const auto& w : ws) {
    t += " L2 4.5 s " + w + " [m] | collision " + w + " [%] | fresh " + w + " |";
    sep += "---|---|---|";
  }
  t += "\n" + sep + "\n";
  for (const auto& r : in.rows) {
    t += "| " + r.id + " |";
    for (const auto& w : ws) {
      t.append(" ").append(fixed(r.metric(w + ".l2_at.4.5"), 3)).append(" | ");
      t.append(fixed(100.0 * r.metric(w + ".col_any.4.5"), 2)).append(" | ");
      t.append(fixed(r.metric(w + ".infra_fresh_fraction"), 2)).append(" |");
    }
    t += "\n";
  }
  return t;
}

std::string paper_table() {
  std::string t =
      "| method (paper, DAIR-V2X) | comm. cost [B/s] | = [Mbit/s] | L2 4.5 s [m] | collision 4.5 s "
      "[%] |\n|---|---|---|---|---|\n";
  for (const auto& r : paper_rows()) {
    t += "| " + std::string(r.method) + " | " + num(r.comm_bytes_per_s) + " | " +
         num(r.comm_bytes_per_s * 8e-6) + " | " + fixed(r.l2_45, 4) + " | " +
         fixed(r.col_45_percent, 4) + " |\n";
  }
  return t;
}

// Minimal Markdown table -> HTML table.
std::string html_table(const std::string& md) {
  std::string out = "<table>\n";
  std::istringstream in(md);
  std::string line;
  int row = 0;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line.rfind("|---", 0) == 0) continue;
    std::vector<std::string> cells;
    std::string cell;
    for (std::size_t i = 1; i < line.size(); ++i) {
      if (line[i] == '|') {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell += line[i];
      }
    }
    const char* tag = row == 0 ? "th" : "td";
    out += "<tr>";
    for (auto& c : cells) {
      while (!c.empty() && c.front() == ' ') c.erase(0, 1);
      while (!c.empty() && c.back() == ' ') c.pop_back();
      out += std::string("<") + tag + ">" + html_escape(c) + "</" + tag + ">";
    }
    out += "</tr>\n";
    ++row;
  }
  return out + "</table>\n";
}

std::string details(const ReportInput& in) {
  const SweepSpec& spec = *in.spec;
  std::string d;
  d += "- sweep file: `" + spec.file.string() + "`; base scenario: `" + spec.scenario.string() +
       "`\n";
  d += "- applied to every point (`set`): ";
  if (spec.set.empty()) d += "nothing";
  for (std::size_t i = 0; i < spec.set.size(); ++i)
    d += (i ? ", " : "") + std::string("`") + spec.set[i] + "`";
  d += "\n- time scale " + num(spec.base.time_scale) +
       ": link rates are multiplied and link delays divided by it, and measured bit rates divided "
       "by it, so every Mbit/s and ms here is scenario time; compute latencies are wall time.\n";
  d += "- model (`wire Mbit/s model`): seal::channel::predict on the point's link profile, offered "
       "one best-effort sample per tick of what the RSU put on its link per tick (RSU egress "
       "offered bytes less 144 B RTPS header per datagram, column pred.sample_bytes; discovery "
       "traffic included, which matters only in very short runs). `link wire` is the link's own "
       "delivered counter over the ticks' window, `wire measured` the vehicle's bps_wire (what its "
       "transport received).\n";
  d += "- L2 is `l2_at` (error at the instant, UniAD convention); `l2_avg` is the ST-P3 average; "
       "collision is `col_any`.\n";
  d += "- every point's run folder (results.json, frames.csv, logs, resolved.yaml) is under "
       "`runs/<point>/`; all columns are in `points.csv` / `points.json`.\n";
  return d;
}

}  // namespace

std::vector<std::string> summarise(const ReportInput& in) {
  auto s = build(in).sentences;
  s.erase(std::remove(s.begin(), s.end(), std::string()), s.end());
  return s;
}

ReportOutput write_report(const ReportInput& in, const fs::path& out_dir,
                          const std::string& gnuplot) {
  ReportOutput out;
  Built b = build(in);
  b.sentences.erase(std::remove(b.sentences.begin(), b.sentences.end(), std::string()),
                    b.sentences.end());
  out.summary = b.sentences;
  const fs::path plots = out_dir / "plots";
  fs::create_directories(plots);
  for (const auto& p : b.plots) {
    if (render(p, plots, gnuplot, out.warnings)) out.plots.push_back(p.name);
  }
  if (gnuplot.empty())
    out.warnings.push_back("gnuplot not found: plot data and scripts written to plots/, no images");
  const SweepSpec& spec = *in.spec;

  std::string md = "# Sweep " + spec.name + "\n\n";
  if (!spec.description.empty()) md += spec.description + "\n\n";
  md += "## Summary\n\n";
  for (const auto& s : out.summary) md += "- " + s + "\n";
  for (const auto& w : out.warnings) md += "- warning: " + w + "\n";
  md += "\n## Plots\n\n";
  std::map<std::string, std::string> titles;
  for (const auto& p : b.plots) titles[p.name] = p.title;
  for (const auto& p : out.plots)
    md += "### " + titles[p] + "\n\n![" + p + "](plots/" + p + ".png)\n\n([SVG](plots/" + p +
          ".svg))\n\n";
  // Closed-loop sweeps have no open-loop figures: their own table and notes, no paper table.
  const bool closed_loop = is_closed_loop(in.rows);
  const std::string table = closed_loop ? cl_table(in) : md_table(in);
  const std::string wtable = weather_table(in), ptable = closed_loop ? "" : paper_table();
  const std::string how = closed_loop ? cl_details(in) : details(in);
  md += "## Points\n\n" + table + "\n";
  if (!wtable.empty()) md += "### Per weather\n\n" + wtable + "\n";
  if (!ptable.empty())
    md += "### The paper's figures (reference, not measured here)\n\n" + ptable + "\n";
  md += "## How this was measured\n\n" + how;
  seal::common::write_file_atomic(out_dir / "report.md", md);

  std::string html = "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>Sweep " +
                     html_escape(spec.name) +
                     "</title>\n<style>body{font-family:sans-serif;max-width:1100px;margin:2em "
                     "auto;padding:0 1em;color:#222}"
                     "table{border-collapse:collapse;font-size:13px;margin:1em 0}td,th{border:1px "
                     "solid #bbb;padding:3px 6px;text-align:right}"
                     "th{background:#eee}td:first-child{text-align:left}img{max-width:100%;border:"
                     "1px solid #ddd}code{background:#f4f4f4}</style>"
                     "</head><body>\n<h1>Sweep " +
                     html_escape(spec.name) + "</h1>\n";
  if (!spec.description.empty()) html += "<p>" + html_escape(spec.description) + "</p>\n";
  html += "<h2>Summary</h2>\n<ul>\n";
  for (const auto& s : out.summary) html += "<li>" + html_escape(s) + "</li>\n";
  for (const auto& w : out.warnings) html += "<li>warning: " + html_escape(w) + "</li>\n";
  html += "</ul>\n<h2>Plots</h2>\n";
  for (const auto& p : out.plots) {
    html += "<h3>" + html_escape(titles[p]) + "</h3>\n<img alt=\"" + p +
            "\" src=\"data:image/png;base64," + base64(read_bytes(plots / (p + ".png"))) + "\">\n";
  }
  html += "<h2>Points</h2>\n" + html_table(table);
  if (!wtable.empty()) html += "<h3>Per weather</h3>\n" + html_table(wtable);
  if (!ptable.empty())
    html += "<h3>The paper's figures (reference, not measured here)</h3>\n" + html_table(ptable);
  html += "<h2>How this was measured</h2>\n<ul>\n";
  std::istringstream dl(how);
  for (std::string line; std::getline(dl, line);) {
    if (line.rfind("- ", 0) == 0) line.erase(0, 2);
    std::string clean;
    for (char c : line) {
      if (c != '`') clean += c;
    }
    html += "<li>" + html_escape(clean) + "</li>\n";
  }
  html += "</ul>\n</body></html>\n";
  seal::common::write_file_atomic(out_dir / "report.html", html);
  return out;
}

}  // namespace seal::sweep
