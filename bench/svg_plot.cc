#include "svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

namespace fabric::bench {
namespace {

constexpr double kWidth = 860, kHeight = 470;
constexpr double kLeft = 80, kRight = 300, kTop = 50, kBottom = 70;
constexpr double kPlotW = kWidth - kLeft - kRight, kPlotH = kHeight - kTop - kBottom;
const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                "#9467bd", "#8c564b", "#e377c2", "#17becf"};

const char* Color(size_t k) { return kPalette[k % (sizeof kPalette / sizeof kPalette[0])]; }

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

std::string TickLabel(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

bool Usable(double v, bool log) { return std::isfinite(v) && (!log || v > 0.0); }

// maps data values to pixels along one axis, with the tick positions
struct Axis {
  bool log = false;
  double lo = 0.0, hi = 1.0;  // data range (log axes: decades, as log10)
  std::vector<double> ticks;  // data values

  double Map(double v, double p0, double p1) const {
    const double t = log ? (std::log10(v) - lo) / (hi - lo) : (v - lo) / (hi - lo);
    return p0 + t * (p1 - p0);
  }
};

Axis MakeAxis(double mn, double mx, bool log, bool include_zero) {
  Axis a;
  a.log = log;
  if (!(mn <= mx)) mn = mx = log ? 1.0 : 0.0;  // no usable data
  if (log) {
    a.lo = std::floor(std::log10(mn));
    a.hi = std::ceil(std::log10(mx));
    if (a.hi <= a.lo) a.hi = a.lo + 1;
    const int decades = static_cast<int>(a.hi - a.lo);
    const int every = decades > 8 ? (decades + 7) / 8 : 1;
    for (int d = 0; d <= decades; d += every) a.ticks.push_back(std::pow(10.0, a.lo + d));
    return a;
  }
  if (include_zero) {
    mn = std::min(mn, 0.0);
    mx = std::max(mx, 0.0);
  }
  if (mx - mn < 1e-300) {
    mx += std::max(1.0, std::abs(mx)) * 0.5;
    mn -= std::max(1.0, std::abs(mn)) * 0.5;
  }
  // a 1-2-5 step giving about five intervals
  const double raw = (mx - mn) / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double f : {1.0, 2.0, 5.0, 10.0}) {
    step = f * mag;
    if (step >= raw) break;
  }
  a.lo = std::floor(mn / step) * step;
  a.hi = std::ceil(mx / step) * step;
  for (double t = a.lo; t <= a.hi + 0.5 * step; t += step) a.ticks.push_back(t);
  return a;
}

void Header(std::ostringstream& s, const std::string& title) {
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << kHeight
    << "\" viewBox=\"0 0 " << kWidth << ' ' << kHeight << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << Num(kWidth / 2) << "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\" font-weight=\"bold\">"
    << XmlEscape(title) << "</text>\n";
}

void YAxis(std::ostringstream& s, const Axis& y, const std::string& label) {
  for (double t : y.ticks) {
    const double py = y.Map(t, kTop + kPlotH, kTop);
    s << "<line x1=\"" << kLeft << "\" y1=\"" << Num(py) << "\" x2=\"" << kLeft + kPlotW << "\" y2=\"" << Num(py)
      << "\" stroke=\"#e0e0e0\"/>\n"
      << "<text x=\"" << kLeft - 6 << "\" y=\"" << Num(py + 4) << "\" text-anchor=\"end\">" << TickLabel(t)
      << "</text>\n";
  }
  s << "<text transform=\"translate(18," << Num(kTop + kPlotH / 2) << ") rotate(-90)\" text-anchor=\"middle\">"
    << XmlEscape(label) << "</text>\n";
}

void Frame(std::ostringstream& s, const std::string& x_label) {
  s << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << kPlotW << "\" height=\"" << kPlotH
    << "\" fill=\"none\" stroke=\"black\"/>\n"
    << "<text x=\"" << Num(kLeft + kPlotW / 2) << "\" y=\"" << kHeight - 18 << "\" text-anchor=\"middle\">"
    << XmlEscape(x_label) << "</text>\n";
}

void LegendEntry(std::ostringstream& s, int row, const std::string& color, const std::string& name, bool ring) {
  const double x = kLeft + kPlotW + 14, y = kTop + 10 + 20 * row;
  if (ring) {
    s << "<circle cx=\"" << Num(x + 9) << "\" cy=\"" << Num(y) << "\" r=\"6\" fill=\"none\" stroke=\"black\" "
      << "stroke-width=\"1.5\"/>\n";
  } else {
    s << "<rect x=\"" << Num(x) << "\" y=\"" << Num(y - 5) << "\" width=\"18\" height=\"10\" fill=\"" << color
      << "\"/>\n";
  }
  s << "<text x=\"" << Num(x + 24) << "\" y=\"" << Num(y + 4) << "\">" << XmlEscape(name) << "</text>\n";
}

void HorizontalLine(std::ostringstream& s, const Axis& y, const ReferenceLine& line) {
  if (!Usable(line.value, y.log)) return;
  const double py = y.Map(line.value, kTop + kPlotH, kTop);
  if (py < kTop || py > kTop + kPlotH) return;
  s << "<line class=\"reference\" x1=\"" << kLeft << "\" y1=\"" << Num(py) << "\" x2=\"" << kLeft + kPlotW
    << "\" y2=\"" << Num(py) << "\" stroke=\"black\" stroke-dasharray=\"6,4\"/>\n"
    << "<text x=\"" << kLeft + kPlotW - 4 << "\" y=\"" << Num(py - 4) << "\" text-anchor=\"end\">"
    << XmlEscape(line.label) << "</text>\n";
}

}  // namespace

std::string XmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string RenderLinePlot(const LinePlot& plot) {
  const double inf = std::numeric_limits<double>::infinity();
  double x0 = inf, x1 = -inf, y0 = inf, y1 = -inf;
  for (const Series& ser : plot.series) {
    for (size_t i = 0; i < std::min(ser.x.size(), ser.y.size()); ++i) {
      if (!Usable(ser.x[i], plot.log_x) || !Usable(ser.y[i], plot.log_y)) continue;
      x0 = std::min(x0, ser.x[i]), x1 = std::max(x1, ser.x[i]);
      y0 = std::min(y0, ser.y[i]), y1 = std::max(y1, ser.y[i]);
    }
  }
  for (const ReferenceLine& l : plot.lines) {
    const bool log = l.horizontal ? plot.log_y : plot.log_x;
    if (!Usable(l.value, log)) continue;
    double& lo = l.horizontal ? y0 : x0;
    double& hi = l.horizontal ? y1 : x1;
    lo = std::min(lo, l.value), hi = std::max(hi, l.value);
  }
  const Axis x = MakeAxis(x0, x1, plot.log_x, false);
  const Axis y = MakeAxis(y0, y1, plot.log_y, false);

  std::ostringstream s;
  Header(s, plot.title);
  YAxis(s, y, plot.y_label);
  for (double t : x.ticks) {
    const double px = x.Map(t, kLeft, kLeft + kPlotW);
    s << "<line x1=\"" << Num(px) << "\" y1=\"" << kTop << "\" x2=\"" << Num(px) << "\" y2=\"" << kTop + kPlotH
      << "\" stroke=\"#e0e0e0\"/>\n"
      << "<text x=\"" << Num(px) << "\" y=\"" << kTop + kPlotH + 18 << "\" text-anchor=\"middle\">" << TickLabel(t)
      << "</text>\n";
  }
  Frame(s, plot.x_label);
  for (const ReferenceLine& l : plot.lines) {
    if (l.horizontal) {
      HorizontalLine(s, y, l);
    } else if (Usable(l.value, x.log)) {
      const double px = x.Map(l.value, kLeft, kLeft + kPlotW);
      s << "<line class=\"reference\" x1=\"" << Num(px) << "\" y1=\"" << kTop << "\" x2=\"" << Num(px)
        << "\" y2=\"" << kTop + kPlotH << "\" stroke=\"black\" stroke-dasharray=\"6,4\"/>\n"
        << "<text x=\"" << Num(px - 4) << "\" y=\"" << kTop + 14 << "\" text-anchor=\"end\">" << XmlEscape(l.label)
        << "</text>\n";
    }
  }
  int row = 0;
  bool any_highlight = false;
  for (size_t k = 0; k < plot.series.size(); ++k) {
    const Series& ser = plot.series[k];
    s << "<g class=\"series\" data-name=\"" << XmlEscape(ser.name) << "\" stroke=\"" << Color(k) << "\" fill=\""
      << Color(k) << "\">\n";
    std::string path;
    for (size_t i = 0; i < std::min(ser.x.size(), ser.y.size()); ++i) {
      if (!Usable(ser.x[i], x.log) || !Usable(ser.y[i], y.log)) continue;
      const double px = x.Map(ser.x[i], kLeft, kLeft + kPlotW), py = y.Map(ser.y[i], kTop + kPlotH, kTop);
      path += (path.empty() ? "M" : " L") + Num(px) + "," + Num(py);
      if (ser.mark != Mark::kLine) {
        s << "<circle cx=\"" << Num(px) << "\" cy=\"" << Num(py) << "\" r=\"3.5\"/>\n";
      }
      if (i < ser.labels.size() && !ser.labels[i].empty()) {
        s << "<text class=\"label\" x=\"" << Num(px + 6) << "\" y=\"" << Num(py - 6)
          << "\" font-size=\"10\" stroke=\"none\">" << XmlEscape(ser.labels[i]) << "</text>\n";
      }
      if (i < ser.highlight.size() && ser.highlight[i]) {
        any_highlight = true;
        s << "<circle class=\"highlight\" cx=\"" << Num(px) << "\" cy=\"" << Num(py)
          << "\" r=\"7\" fill=\"none\" stroke=\"black\" stroke-width=\"1.5\"/>\n";
      }
    }
    if (ser.mark != Mark::kPoints && !path.empty()) {
      s << "<path d=\"" << path << "\" fill=\"none\" stroke-width=\"1.8\"/>\n";
    }
    s << "</g>\n";
    LegendEntry(s, row++, Color(k), ser.name, false);
  }
  if (any_highlight && !plot.highlight_label.empty()) LegendEntry(s, row++, "", plot.highlight_label, true);
  s << "</svg>\n";
  return s.str();
}

std::string RenderBarPlot(const BarPlot& plot) {
  const size_t nc = plot.categories.size();
  const bool log = plot.log_y && !plot.stacked;
  const double inf = std::numeric_limits<double>::infinity();
  double y0 = inf, y1 = -inf;
  for (size_t c = 0; c < nc; ++c) {
    double stack = 0.0;
    for (const Series& ser : plot.series) {
      const double v = c < ser.y.size() ? ser.y[c] : 0.0;
      if (!Usable(v, log)) continue;
      if (plot.stacked) {
        stack += std::max(v, 0.0);
        y1 = std::max(y1, stack);
        y0 = std::min(y0, 0.0);
      } else {
        y0 = std::min(y0, v), y1 = std::max(y1, v);
      }
    }
  }
  for (const ReferenceLine& l : plot.lines) {
    if (Usable(l.value, log)) y0 = std::min(y0, l.value), y1 = std::max(y1, l.value);
  }
  const Axis y = MakeAxis(y0, y1, log, !log);
  std::ostringstream s;
  Header(s, plot.title);
  YAxis(s, y, plot.y_label);
  const double band = nc > 0 ? kPlotW / static_cast<double>(nc) : kPlotW;
  for (size_t c = 0; c < nc; ++c) {
    s << "<text x=\"" << Num(kLeft + band * (c + 0.5)) << "\" y=\"" << kTop + kPlotH + 18
      << "\" text-anchor=\"middle\">" << XmlEscape(plot.categories[c]) << "</text>\n";
  }
  Frame(s, plot.x_label);
  const double base_px = log ? kTop + kPlotH : y.Map(0.0, kTop + kPlotH, kTop);
  std::vector<double> stack(nc, 0.0);
  const size_t ns = std::max<size_t>(plot.series.size(), 1);
  for (size_t k = 0; k < plot.series.size(); ++k) {
    const Series& ser = plot.series[k];
    s << "<g class=\"series\" data-name=\"" << XmlEscape(ser.name) << "\" fill=\"" << Color(k) << "\">\n";
    for (size_t c = 0; c < nc; ++c) {
      const double v = c < ser.y.size() ? ser.y[c] : 0.0;
      if (!Usable(v, log)) continue;
      double left, width, top, bottom;
      if (plot.stacked) {
        width = band * 0.6, left = kLeft + band * c + band * 0.2;
        bottom = y.Map(stack[c], kTop + kPlotH, kTop);
        stack[c] += std::max(v, 0.0);
        top = y.Map(stack[c], kTop + kPlotH, kTop);
      } else {
        width = band * 0.8 / static_cast<double>(ns), left = kLeft + band * c + band * 0.1 + width * k;
        top = y.Map(v, kTop + kPlotH, kTop), bottom = base_px;
      }
      if (top > bottom) std::swap(top, bottom);
      s << "<rect x=\"" << Num(left) << "\" y=\"" << Num(top) << "\" width=\"" << Num(width) << "\" height=\""
        << Num(bottom - top) << "\"><title>" << XmlEscape(ser.name + " / " + plot.categories[c] + ": " + TickLabel(v))
        << "</title></rect>\n";
    }
    s << "</g>\n";
    LegendEntry(s, static_cast<int>(k), Color(k), ser.name, false);
  }
  for (const ReferenceLine& l : plot.lines) HorizontalLine(s, y, l);
  s << "</svg>\n";
  return s.str();
}

Status SaveText(const std::string& path, const std::string& text) {
  std::ofstream file(path, std::ios::binary);
  if (!file) return Error{"cannot write " + path};
  file << text;
  if (!file) return Error{"write failed: " + path};
  return Status::Ok();
}

}  // namespace fabric::bench
