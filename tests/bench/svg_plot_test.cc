#include "svg_plot.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "xml_check.h"

namespace fabric::bench {
namespace {

using testing::CountOccurrences;
using testing::XmlProblem;

TEST(XmlCheck, CatchesBrokenDocuments) {
  // the checker itself must be able to fail, or the SVG tests prove nothing
  EXPECT_EQ(XmlProblem("<svg><g></g></svg>"), "");
  EXPECT_NE(XmlProblem("<svg><g></svg>"), "");
  EXPECT_NE(XmlProblem("<svg a=1></svg>"), "");
  EXPECT_NE(XmlProblem("<svg>a & b</svg>"), "");
  EXPECT_NE(XmlProblem("<svg></svg><svg></svg>"), "");
  EXPECT_NE(XmlProblem("<svg x=\"<\"></svg>"), "");
}

LinePlot ThreeSeries() {
  LinePlot p;
  p.title = "Step time <median> & \"tails\"";
  p.x_label = "vertices";
  p.y_label = "time (µs)";
  p.log_x = p.log_y = true;
  for (int k = 0; k < 3; ++k) {
    Series s = NamedSeries("series " + std::to_string(k) + " <&>");
    for (int i = 1; i <= 4; ++i) {
      s.x.push_back(std::pow(4.0, i));
      s.y.push_back(std::pow(10.0, i + k));
    }
    s.highlight = {true, false, false, true};
    s.labels = {"a", "", "c<", "d"};
    p.series.push_back(s);
  }
  p.lines = {{true, 1000.0, "1 ms"}};
  p.highlight_label = "fits the budget";
  return p;
}

TEST(SvgPlot, LinePlotIsWellFormedWithOneGroupPerSeries) {
  const std::string svg = RenderLinePlot(ThreeSeries());
  std::string root;
  EXPECT_EQ(XmlProblem(svg, &root), "") << svg;
  EXPECT_EQ(root, "svg");
  EXPECT_EQ(CountOccurrences(svg, "class=\"series\""), 3);
  EXPECT_EQ(CountOccurrences(svg, "class=\"highlight\""), 6);
  EXPECT_EQ(CountOccurrences(svg, "class=\"reference\""), 1);
  EXPECT_NE(svg.find("series 2 &lt;&amp;&gt;"), std::string::npos);  // names are escaped
  EXPECT_NE(svg.find("time (µs)"), std::string::npos);                // axis labels are written
  EXPECT_EQ(CountOccurrences(svg, "class=\"label\""), 3 * 3);          // empty point labels are left out
  EXPECT_NE(svg.find(">c&lt;</text>"), std::string::npos);
}

TEST(SvgPlot, LogAxesSkipPointsTheyCannotShow) {
  LinePlot p = ThreeSeries();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  p.series[0].y = {-1.0, 0.0, nan, 100.0};  // only one point can be drawn on a log axis
  p.series[0].highlight.clear();
  const std::string svg = RenderLinePlot(p);
  EXPECT_EQ(XmlProblem(svg), "");
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("inf"), std::string::npos);
  // markers (1 + 4 + 4) and the legend's ring; highlight rings of series 1 and 2 only
  EXPECT_EQ(CountOccurrences(svg, "<circle cx"), 9 + 1);
  EXPECT_EQ(CountOccurrences(svg, "class=\"highlight\""), 2 + 2);
}

TEST(SvgPlot, EmptyPlotIsStillWellFormed) {
  LinePlot p;
  p.series.push_back(NamedSeries("nothing"));
  const std::string svg = RenderLinePlot(p);
  EXPECT_EQ(XmlProblem(svg), "");
  EXPECT_EQ(CountOccurrences(svg, "class=\"series\""), 1);
}

TEST(SvgPlot, BarPlotsGroupedAndStacked) {
  for (bool stacked : {false, true}) {
    BarPlot b;
    b.title = "split";
    b.y_label = "µs";
    b.categories = {"16²", "32²", "64²"};
    for (int k = 0; k < 4; ++k) {
      Series s = NamedSeries("part " + std::to_string(k));
      s.y = {1.0 + k, 2.0 + k, 4.0 + k};
      b.series.push_back(s);
    }
    b.stacked = stacked;
    const std::string svg = RenderBarPlot(b);
    EXPECT_EQ(XmlProblem(svg), "") << svg;
    EXPECT_EQ(CountOccurrences(svg, "class=\"series\""), 4);
    EXPECT_EQ(CountOccurrences(svg, "<rect x="), 1 + 4 * 3 + 4);  // frame, bars, legend swatches
  }
}

}  // namespace
}  // namespace fabric::bench
