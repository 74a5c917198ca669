// A dependency-free SVG plotter for benchmark figures: line/scatter plots with linear or log
// axes, and grouped or stacked bar charts. Every series is one <g class="series"> element,
// so a figure can be checked (and read) without a renderer.
#pragma once

#include <string>
#include <vector>

#include "fabric/common/result.h"

namespace fabric::bench {

enum class Mark { kLine, kPoints, kLinePoints };

struct Series {
  std::string name;
  std::vector<double> x, y;  // equal lengths; non-finite points (and non-positive on a log axis) are skipped
  Mark mark = Mark::kLinePoints;
  // optional, one per point: drawn as a ring around the marker (e.g. "fits the 1 kHz budget")
  std::vector<bool> highlight;
  // optional, one per point: a small label beside the marker (e.g. the setting it ran with)
  std::vector<std::string> labels;
};

inline Series NamedSeries(std::string name, Mark mark = Mark::kLinePoints) {
  Series s;
  s.name = std::move(name);
  s.mark = mark;
  return s;
}

// A horizontal (y = value) or vertical (x = value) dashed reference line, e.g. a deadline.
struct ReferenceLine {
  bool horizontal = true;
  double value = 0.0;
  std::string label;
};

struct LinePlot {
  std::string title, x_label, y_label;  // labels carry their units, e.g. "step time (µs)"
  bool log_x = false, log_y = false;
  std::vector<Series> series;
  std::vector<ReferenceLine> lines;
  std::string highlight_label;  // legend text for highlighted points (empty: no legend entry)
};

struct BarPlot {
  std::string title, x_label, y_label;
  std::vector<std::string> categories;  // one group (or stack) per category
  std::vector<Series> series;           // series[k].y[c]: value of series k in category c
  bool stacked = false;                 // stacked bars (linear axis only)
  bool log_y = false;                   // grouped bars only
  std::vector<ReferenceLine> lines;     // horizontal lines only
};

std::string RenderLinePlot(const LinePlot& plot);
std::string RenderBarPlot(const BarPlot& plot);

// Escapes &, <, >, " and ' for SVG text and attribute values.
std::string XmlEscape(const std::string& text);

Status SaveText(const std::string& path, const std::string& text);

}  // namespace fabric::bench
