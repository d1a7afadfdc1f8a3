// `tpg report`'s HTML pieces (report_html.hpp).
#include "report_html.hpp"

#include <fmt/format.h>
#include <graphviz/gvc.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace tpg_app::report {
namespace {

// A colour-blind-safe qualitative palette (Okabe and Ito).
constexpr std::array<const char*, 8> kColours{"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                              "#E69F00", "#56B4E9", "#000000", "#F0E442"};

const char* colour(std::size_t i) { return kColours[i % kColours.size()]; }

// Round tick positions covering [lo, hi]: steps of 1, 2 or 5 times a power of ten, about `n` of them.
std::vector<double> ticks(double lo, double hi, int n = 5) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / n;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) t.push_back(std::fabs(v) < step * 1e-9 ? 0 : v);
  return t;
}

// A tick's label: no trailing zeros, thousands and millions shortened.
std::string tick_label(double v) {
  const double a = std::fabs(v);
  if (a >= 1e6) return fmt::format("{:g}M", v / 1e6);
  if (a >= 1e4) return fmt::format("{:g}k", v / 1e3);
  return fmt::format("{:g}", v);
}

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(hi >= lo); }
  // A flat range gets some height; an empty one [0, 1].
  void settle() {
    if (empty()) {
      lo = 0;
      hi = 1;
    } else if (hi == lo) {
      const double pad = std::max(1.0, std::fabs(lo) * 0.1);
      lo -= pad;
      hi += pad;
    }
  }
};

// The frame, ticks, grid and labels of a chart with pixel mapping px(x), py(y).
struct Frame {
  Frame(int w, int h) : width(w), height(h) {}
  int width, height, left = 64, right = 16, top = 28, bottom = 44;
  Range x, y;
  double px(double v) const { return left + (v - x.lo) / (x.hi - x.lo) * (width - left - right); }
  double py(double v) const { return height - bottom - (v - y.lo) / (y.hi - y.lo) * (height - top - bottom); }

  std::string open(const std::string& title) const {
    return fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
        "role=\"img\" aria-label=\"{2}\" class=\"chart\">"
        "<text x=\"{3}\" y=\"18\" class=\"title\">{2}</text>",
        width, height, escape(title), left);
  }
  std::string axes(const std::string& x_label, const std::string& y_label, bool x_ticks = true) const {
    std::string s;
    for (const double t : ticks(y.lo, y.hi)) {
      const double yy = py(t);
      s += fmt::format("<line x1=\"{}\" x2=\"{}\" y1=\"{:.1f}\" y2=\"{:.1f}\" class=\"grid\"/>", left, width - right, yy, yy);
      s += fmt::format("<text x=\"{}\" y=\"{:.1f}\" class=\"ytick\">{}</text>", left - 6, yy + 4, tick_label(t));
    }
    if (x_ticks)
      for (const double t : ticks(x.lo, x.hi, 6)) {
        const double xx = px(t);
        s += fmt::format("<line x1=\"{:.1f}\" x2=\"{:.1f}\" y1=\"{}\" y2=\"{}\" class=\"axis\"/>", xx, xx,
                         height - bottom, height - bottom + 4);
        s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" class=\"xtick\">{}</text>", xx, height - bottom + 16, tick_label(t));
      }
    s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" class=\"frame\"/>", left, top,
                     width - left - right, height - top - bottom);
    s += fmt::format("<text x=\"{}\" y=\"{}\" class=\"xlabel\">{}</text>", (left + width - right) / 2, height - 6,
                     escape(x_label));
    s += fmt::format("<text transform=\"translate(14 {}) rotate(-90)\" class=\"ylabel\">{}</text>",
                     (top + height - bottom) / 2, escape(y_label));
    return s;
  }
};

}  // namespace

std::string escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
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

// Base64 (RFC 4648) by hand: none of the project's Debian libraries offers it, and it is a few lines.
std::string data_uri(std::string_view mime, std::span<const std::uint8_t> bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out = fmt::format("data:{};base64,", mime);
  out.reserve(out.size() + (bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const std::uint32_t v = (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8) | bytes[i + 2];
    for (const int shift : {18, 12, 6, 0}) out += kAlphabet[(v >> shift) & 63];
  }
  if (const std::size_t rest = bytes.size() - i; rest > 0) {
    const std::uint32_t v = (std::uint32_t{bytes[i]} << 16) | (rest == 2 ? std::uint32_t{bytes[i + 1]} << 8 : 0);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += rest == 2 ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string svg_chart(const Chart& c) {
  Frame f(c.width, c.height);
  for (const Series& s : c.series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
        f.x.add(s.x[i]);
        f.y.add(s.y[i]);
      }
  // The legend goes in a row above the frame: beside the title when there is room, else below it.
  std::vector<double> legend_x;
  double legend_end = 0;
  const double title_end = f.left + 7.5 * static_cast<double>(c.title.size()) + 24;
  if (c.series.size() > 1) {
    double x = 0;
    for (const Series& s : c.series) {
      legend_x.push_back(x);
      x += 22 + 6.2 * static_cast<double>(s.name.size()) + 10;
    }
    legend_end = x;
  }
  const bool legend_row = !legend_x.empty() && title_end + legend_end > c.width - f.right;
  if (legend_row) f.top += 18;
  const double legend_left = legend_row ? f.left : c.width - f.right - legend_end;
  const double legend_y = legend_row ? 38 : 18;
  const bool empty = f.x.empty();
  if (std::isfinite(c.x_lo) && std::isfinite(c.x_hi) && c.x_hi > c.x_lo) {
    f.x.lo = c.x_lo;
    f.x.hi = c.x_hi;
  }
  f.x.settle();
  f.y.settle();
  // A little room above and below, so that points on the extremes are not cut by the frame.
  const double pad = (f.y.hi - f.y.lo) * 0.03;
  f.y.lo -= pad;
  f.y.hi += pad;
  std::string svg = f.open(c.title) + f.axes(c.x_label, c.y_label);
  for (std::size_t k = 0; k < legend_x.size(); ++k)
    svg += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"10\" height=\"10\" fill=\"{}\"/>"
                       "<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"legend\">{}</text>",
                       legend_left + legend_x[k], legend_y - 9, colour(k), legend_left + legend_x[k] + 14, legend_y,
                       escape(c.series[k].name));
  if (empty)
    svg += fmt::format("<text x=\"{}\" y=\"{}\" class=\"note\">no finite values</text>", c.width / 2, c.height / 2);
  for (std::size_t k = 0; k < c.series.size(); ++k) {
    const Series& s = c.series[k];
    std::string path;
    bool pen_down = false;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        pen_down = false;
        continue;
      }
      if (s.points) {
        svg += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"1.8\" fill=\"{}\"/>", f.px(s.x[i]), f.py(s.y[i]),
                           colour(k));
      } else {
        path += fmt::format("{}{:.1f},{:.1f}", pen_down ? " L" : " M", f.px(s.x[i]), f.py(s.y[i]));
        pen_down = true;
      }
    }
    if (!path.empty())
      svg += fmt::format("<path d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\"/>", path, colour(k));
  }
  return svg + "</svg>";
}

std::string svg_strips(const std::string& title, const std::string& y_label, const std::vector<Strip>& strips,
                       int width, int height) {
  Frame f(width, height);
  f.bottom = 64;
  f.right = 48;  // the last group's label is turned and reaches right
  for (const Strip& s : strips)
    for (const double v : s.values) f.y.add(v);
  f.y.settle();
  f.x.lo = 0;
  f.x.hi = std::max<double>(1, static_cast<double>(strips.size()));
  std::string svg = f.open(title) + f.axes("", y_label, false);
  const double band = (width - f.left - f.right) / f.x.hi;
  for (std::size_t k = 0; k < strips.size(); ++k) {
    const Strip& s = strips[k];
    const double centre = f.px(static_cast<double>(k) + 0.5);
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      if (!std::isfinite(s.values[i])) continue;
      // A fixed, deterministic jitter so that equal returns do not hide each other.
      const double jitter = (static_cast<double>((i * 37) % 17) / 16.0 - 0.5) * band * 0.5;
      svg += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"2\" fill=\"{}\" fill-opacity=\"0.55\"/>",
                         centre + jitter, f.py(s.values[i]), colour(k));
      sum += s.values[i];
      ++n;
    }
    if (n > 0) {
      const double mean = sum / static_cast<double>(n);
      svg += fmt::format("<line x1=\"{:.1f}\" x2=\"{:.1f}\" y1=\"{:.1f}\" y2=\"{:.1f}\" class=\"mean\"/>",
                         centre - band * 0.35, centre + band * 0.35, f.py(mean), f.py(mean));
    }
    svg += fmt::format("<text transform=\"translate({:.1f} {}) rotate(20)\" class=\"strip\">{}</text>", centre - 4,
                       height - f.bottom + 14, escape(s.label));
  }
  return svg + "</svg>";
}

std::string dot_to_svg(const std::string& dot) {
  // One Graphviz context per call: the report draws one or two graphs.
  const std::unique_ptr<GVC_t, int (*)(GVC_t*)> gvc(gvContext(), gvFreeContext);
  if (!gvc) throw std::runtime_error("Graphviz: gvContext failed");
  const std::unique_ptr<Agraph_t, int (*)(Agraph_t*)> g(agmemread(dot.c_str()), agclose);
  if (!g) throw std::runtime_error("Graphviz could not read the champion's DOT text");
  if (gvLayout(gvc.get(), g.get(), "dot") != 0) throw std::runtime_error("Graphviz could not lay out the champion's graph");
  char* data = nullptr;
  unsigned int length = 0;
  const int rc = gvRenderData(gvc.get(), g.get(), "svg", &data, &length);
  std::string svg = rc == 0 && data ? std::string(data, length) : std::string();
  if (data) gvFreeRenderData(data);
  gvFreeLayout(gvc.get(), g.get());
  if (svg.empty()) throw std::runtime_error("Graphviz could not write the champion's graph as SVG");
  // Inline SVG: no XML declaration or DOCTYPE.
  if (const std::size_t at = svg.find("<svg"); at != std::string::npos) svg.erase(0, at);
  return svg;
}

std::string page(const std::string& title, const std::string& body) {
  static constexpr std::string_view kStyle = R"(
body { font: 15px/1.45 system-ui, sans-serif; margin: 2em auto; max-width: 1100px; padding: 0 1em; color: #222; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; } h2 { margin-top: 1.8em; border-bottom: 1px solid #ddd; }
.sub { color: #555; margin-top: 0; }
table { border-collapse: collapse; margin: 0.6em 0; font-variant-numeric: tabular-nums; }
th, td { border: 1px solid #ccc; padding: 3px 8px; text-align: right; } th { background: #f3f3f3; }
td { white-space: nowrap; } td.l, th.l { text-align: left; } tr.sel td { background: #eef6ff; font-weight: 600; }
figure { margin: 1em 0; } figcaption { color: #555; font-size: 0.9em; }
figure.bad { outline: 3px solid #d00; }
.charts { display: flex; flex-wrap: wrap; gap: 0 1.5em; }
.charts figure { flex: 0 1 530px; } .charts figure.wide { flex-basis: 100%; }
svg.chart { width: 100%; height: auto; }
.graph { overflow: auto; max-height: 720px; border: 1px solid #eee; cursor: zoom-in; }
.graph svg { max-width: 100%; height: auto; } .graph.full { cursor: zoom-out; } .graph.full svg { max-width: none; }
.wide-table { overflow-x: auto; } td small { color: #666; }
img { max-width: 100%; } pre { background: #f7f7f7; padding: 0.8em; overflow: auto; font-size: 13px; }
svg.chart text { font: 11px system-ui, sans-serif; fill: #333; }
svg.chart .title { font-size: 13px; font-weight: 600; }
svg.chart .ytick { text-anchor: end; } svg.chart .xtick, svg.chart .xlabel, svg.chart .ylabel { text-anchor: middle; }
svg.chart .grid { stroke: #e6e6e6; } svg.chart .axis { stroke: #888; }
svg.chart .frame { fill: none; stroke: #888; } svg.chart .mean { stroke: #000; stroke-width: 2; }
svg.chart .note { text-anchor: middle; fill: #999; }
)";
  // Checks each figure once the page (images included) has loaded.
  static constexpr std::string_view kCheck = R"(
window.addEventListener('load', function () {
  var figures = document.querySelectorAll('figure'), ok = 0;
  figures.forEach(function (f) {
    var drawn = true;
    f.querySelectorAll('img').forEach(function (i) { if (!(i.complete && i.naturalWidth > 0)) drawn = false; });
    f.querySelectorAll('svg').forEach(function (s) {
      var b = s.getBBox(); if (!(b.width > 0 && b.height > 0)) drawn = false;
    });
    if (!f.querySelector('img, svg')) drawn = false;
    if (drawn) ok++; else { f.classList.add('bad'); console.error('figure did not draw: ' + f.id); }
  });
  document.querySelectorAll('.graph').forEach(function (g) {
    g.addEventListener('click', function () { g.classList.toggle('full'); });
  });
  document.body.dataset.figuresOk = ok;
  document.body.dataset.figuresTotal = figures.length;
});
)";
  return fmt::format("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                     "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
                     "<title>{}</title><style>{}</style></head>\n<body>\n{}\n<script>{}</script>\n</body></html>\n",
                     escape(title), kStyle, body, kCheck);
}

}  // namespace tpg_app::report
