#pragma once
// The pieces of `tpg report`'s self-contained HTML (apps/report.cpp): escaping, data URIs, charts
// drawn as inline SVG, and a champion's graph laid out by Graphviz (libgvc) as SVG. Nothing in the
// page refers to the network or to another file.

#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace tpg_app::report {

/// Text for HTML element content and attribute values (& < > " ').
std::string escape(std::string_view s);

/// "data:<mime>;base64,..." of the bytes.
std::string data_uri(std::string_view mime, std::span<const std::uint8_t> bytes);

/// One line (or set of points) of a chart. Non-finite y values break the line (and are not drawn).
struct Series {
  std::string name;
  std::vector<double> x, y;
  bool points = false;  ///< dots instead of a line
};

struct Chart {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  int width = 640, height = 300;
  /// The x range when set (e.g. the same generations for charts side by side); else the data's.
  double x_lo = std::numeric_limits<double>::quiet_NaN(), x_hi = std::numeric_limits<double>::quiet_NaN();
};

/// A line chart as an <svg> element (axes with round ticks, a legend when there are several series).
/// A chart without one finite point says so inside the frame.
std::string svg_chart(const Chart& c);

/// Dots of each group's values side by side (a strip plot), with each group's mean as a bar: the
/// spread of episode returns per agent or per run.
struct Strip {
  std::string label;
  std::vector<double> values;
};
std::string svg_strips(const std::string& title, const std::string& y_label, const std::vector<Strip>& strips,
                       int width = 640, int height = 300);

/// Graphviz DOT text laid out with `dot` and written as an <svg> element (the XML prologue dropped),
/// in process through libgvc. Throws std::runtime_error when Graphviz cannot read or lay it out.
std::string dot_to_svg(const std::string& dot);

/// A whole page: the title, a style sheet, the body, and a script that checks on load that every
/// <figure> drew (an <img> decoded with a size, an <svg> with a non-empty box) and records it as
/// data-figures-ok / data-figures-total on <body> (the report test reads them from the DOM); a
/// figure that did not draw is marked and reported on the console.
std::string page(const std::string& title, const std::string& body);

}  // namespace tpg_app::report
