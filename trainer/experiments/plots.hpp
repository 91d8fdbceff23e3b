// The report's pictures, drawn with cairo and returned as PNG bytes (the caller writes them
// atomically): bar charts with error bars, learning curves, and designs on their terrain.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "experiments/report.hpp"
#include "robogan/design.hpp"
#include "robogan/terrain.hpp"

namespace robogan::experiments {

struct BarSeries {
  std::string name;
  std::vector<double> value, error;  // one per category; NaN: no bar
  std::uint32_t rgb = 0x4477aa;
};

struct BarChart {
  std::string title, y_label;
  std::vector<std::string> categories;
  std::vector<BarSeries> series;
  double reference = kNaN;  // a dashed horizontal line, e.g. the mean optimum
  std::string reference_label;
};
std::string bar_chart_png(const BarChart& chart);

struct LineSeries {
  std::string name;
  std::vector<double> x, y;
  std::uint32_t rgb = 0x4477aa;
};

struct LineChart {
  std::string title, x_label, y_label;
  std::vector<LineSeries> series;
};
std::string line_chart_png(const LineChart& chart);

// One row per terrain: its height map (darker is higher, on one scale for all terrains) with designs drawn over it, each a
// chassis with its six ports coloured by module type and labelled with J.
struct DesignRow {
  Terrain terrain;
  std::string caption;
  std::vector<std::pair<Design, double>> designs;  // (design, J m)
};
std::string designs_png(const std::vector<DesignRow>& rows);

// Colours of the module types in every picture (legs red, wheels blue, leg-wheels teal).
std::uint32_t module_colour(Module m);

// Colours used for the methods in every picture (by position in the suite's method list).
std::uint32_t method_colour(std::size_t index);

}  // namespace robogan::experiments
