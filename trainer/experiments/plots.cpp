#include "experiments/plots.hpp"

#include "experiments/canvas.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace robogan::experiments {

namespace {

std::string tick_label(double v) {
  char b[32];
  if (std::fabs(v) >= 1000) std::snprintf(b, sizeof b, "%.0fk", v / 1000);
  else if (std::fabs(v) >= 10 || v == std::floor(v)) std::snprintf(b, sizeof b, "%.0f", v);
  else std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

// A "nice" step for about `target` ticks over [0, hi].
double nice_step(double hi, int target) {
  const double raw = hi / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * p) return m * p;
  return 10 * p;
}

struct Frame {
  double left = 70, right = 20, top = 40, bottom = 90;
  double w, h;
  double x0() const { return left; }
  double x1() const { return w - right; }
  double y0() const { return h - bottom; }  // the axis
  double y1() const { return top; }
};

void axes(Canvas& c, const Frame& f, double lo, double hi, const std::string& title, const std::string& y_label, double& scale) {
  const double step = nice_step(hi - lo, 6);
  scale = (f.y0() - f.y1()) / (hi - lo);
  c.colour(0x000000);
  c.text(title, f.w / 2, 24, 15, 0.5);
  c.text(y_label, 18, (f.y0() + f.y1()) / 2, 12, 0.5, -M_PI / 2);
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9; v += step) {
    const double y = f.y0() - (v - lo) * scale;
    c.colour(0xdddddd);
    c.line(f.x0(), y, f.x1(), y, 1);
    c.colour(0x000000);
    c.text(tick_label(v), f.x0() - 6, y + 4, 11, 1);
  }
  c.line(f.x0(), f.y0(), f.x1(), f.y0(), 1.2);
  c.line(f.x0(), f.y0(), f.x0(), f.y1(), 1.2);
}

}  // namespace

std::uint32_t method_colour(std::size_t index) {
  static const std::uint32_t palette[] = {0x999999, 0x88ccee, 0x44aa99, 0x117733, 0xddcc77,
                                          0xcc6677, 0xaa4499, 0x6699cc, 0x332288};
  return palette[index % (sizeof palette / sizeof palette[0])];
}

std::string bar_chart_png(const BarChart& chart) {
  Frame f;
  f.w = std::max(480.0, 90.0 * static_cast<double>(chart.categories.size()) + 100);
  f.h = 380;
  Canvas c(static_cast<int>(f.w), static_cast<int>(f.h));
  double hi = std::isfinite(chart.reference) ? chart.reference : 0;
  for (const auto& s : chart.series)
    for (std::size_t i = 0; i < s.value.size(); ++i)
      if (std::isfinite(s.value[i])) hi = std::max(hi, s.value[i] + (i < s.error.size() && std::isfinite(s.error[i]) ? s.error[i] : 0));
  hi = hi > 0 ? hi * 1.1 : 1;
  double scale = 1;
  axes(c, f, 0, hi, chart.title, chart.y_label, scale);
  const double slot = (f.x1() - f.x0()) / static_cast<double>(std::max<std::size_t>(1, chart.categories.size()));
  const double ns = static_cast<double>(std::max<std::size_t>(1, chart.series.size()));
  const double bar = slot * 0.7 / ns;
  for (std::size_t k = 0; k < chart.categories.size(); ++k) {
    const double cx = f.x0() + slot * (static_cast<double>(k) + 0.5);
    for (std::size_t s = 0; s < chart.series.size(); ++s) {
      const BarSeries& se = chart.series[s];
      if (k >= se.value.size() || !std::isfinite(se.value[k])) continue;
      const double x = cx - slot * 0.35 + bar * static_cast<double>(s);
      const double y = f.y0() - se.value[k] * scale;
      c.colour(se.rgb);
      cairo_rectangle(c.cr, x, y, bar * 0.92, se.value[k] * scale);
      cairo_fill(c.cr);
      if (k < se.error.size() && std::isfinite(se.error[k]) && se.error[k] > 0) {
        c.colour(0x000000);
        const double xm = x + bar * 0.46, e = se.error[k] * scale;
        c.line(xm, y - e, xm, std::min(f.y0(), y + e), 1.2);
        c.line(xm - 4, y - e, xm + 4, y - e, 1.2);
        c.line(xm - 4, std::min(f.y0(), y + e), xm + 4, std::min(f.y0(), y + e), 1.2);
      }
    }
    c.colour(0x000000);
    c.text(chart.categories[k], cx + 4, f.y0() + 12, 11, 1, -M_PI / 5);
  }
  if (std::isfinite(chart.reference)) {
    const double y = f.y0() - chart.reference * scale;
    c.colour(0xcc3311);
    const double dash[] = {6, 4};
    cairo_set_dash(c.cr, dash, 2, 0);
    c.line(f.x0(), y, f.x1(), y, 1.5);
    cairo_set_dash(c.cr, nullptr, 0, 0);
    c.text(chart.reference_label, f.x1() - 4, y - 5, 11, 1);
  }
  if (chart.series.size() > 1) {
    double x = f.x0() + 10;
    for (const auto& s : chart.series) {
      c.colour(s.rgb);
      cairo_rectangle(c.cr, x, f.y1() - 4, 12, 12);
      cairo_fill(c.cr);
      c.colour(0x000000);
      c.text(s.name, x + 16, f.y1() + 6, 11);
      x += 30 + 6.5 * static_cast<double>(s.name.size());
    }
  }
  return c.png();
}

std::string line_chart_png(const LineChart& chart) {
  Frame f;
  f.w = 640;
  f.h = 400;
  f.bottom = 60;
  f.right = 150;
  Canvas c(static_cast<int>(f.w), static_cast<int>(f.h));
  double xhi = 0, yhi = 0;
  // A point that is not finite (a diverged run's NaN) is a gap in its line, not the axis's end.
  const auto finite_point = [](const LineSeries& s, std::size_t i) { return std::isfinite(s.x[i]) && std::isfinite(s.y[i]); };
  for (const auto& s : chart.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!finite_point(s, i)) continue;
      xhi = std::max(xhi, s.x[i]);
      yhi = std::max(yhi, s.y[i]);
    }
  }
  xhi = xhi > 0 ? xhi : 1;
  yhi = yhi > 0 ? yhi * 1.1 : 1;
  double scale = 1;
  axes(c, f, 0, yhi, chart.title, chart.y_label, scale);
  const double xscale = (f.x1() - f.x0()) / xhi;
  const double xstep = nice_step(xhi, 6);
  c.colour(0x000000);
  for (double v = 0; v <= xhi + 1e-9; v += xstep) c.text(tick_label(v), f.x0() + v * xscale, f.y0() + 16, 11, 0.5);
  c.text(chart.x_label, (f.x0() + f.x1()) / 2, f.h - 16, 12, 0.5);
  double ly = f.y1() + 10;
  for (const auto& s : chart.series) {
    if (s.x.empty()) continue;
    c.colour(s.rgb);
    cairo_set_line_width(c.cr, 1.8);
    bool pen_down = false;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!finite_point(s, i)) {
        pen_down = false;
        continue;
      }
      const double px = f.x0() + s.x[i] * xscale, py = f.y0() - s.y[i] * scale;
      if (pen_down) cairo_line_to(c.cr, px, py);
      else cairo_move_to(c.cr, px, py);
      pen_down = true;
    }
    cairo_stroke(c.cr);
    c.line(f.x1() + 10, ly, f.x1() + 28, ly, 3);
    c.colour(0x000000);
    c.text(s.name, f.x1() + 32, ly + 4, 11);
    ly += 18;
  }
  return c.png();
}

std::uint32_t module_colour(Module m) {
  switch (m) {
    case Module::kLeg: return 0xcc3311;
    case Module::kWheel: return 0x0077bb;
    case Module::kLegWheel: return 0x009988;
    case Module::kNone: break;
  }
  return 0xffffff;
}

namespace {

// A chassis seen from above, front to the right: ports 0-2 on the left side (front to back is
// 0, 1, 2), 3-5 on the right, as robot_model.hpp numbers them.
void draw_design(Canvas& c, const Design& d, double cx, double cy, double size) {
  c.colour(0xffffff, 0.85);
  cairo_rectangle(c.cr, cx - size, cy - size * 0.9, size * 2, size * 1.8);
  cairo_fill(c.cr);
  c.colour(0x333333);
  cairo_set_line_width(c.cr, 1.5);
  cairo_rectangle(c.cr, cx - size * 0.6, cy - size * 0.4, size * 1.2, size * 0.8);
  cairo_stroke(c.cr);
  for (int p = 0; p < kPortCount; ++p) {
    const double along = (1 - (p % 3)) * size * 0.55;  // front (+x) to back
    const double side = p < 3 ? -1 : 1;
    const Module m = d.ports[static_cast<std::size_t>(p)];
    cairo_new_sub_path(c.cr);
    cairo_arc(c.cr, cx + along, cy + side * size * 0.62, size * 0.22, 0, 2 * M_PI);
    c.colour(module_colour(m));
    if (m == Module::kNone) {
      c.colour(0x999999);
      cairo_set_line_width(c.cr, 1);
      cairo_stroke(c.cr);
    } else {
      cairo_fill(c.cr);
    }
  }
}
}  // namespace

std::string designs_png(const std::vector<DesignRow>& rows) {
  const double cell = 14;  // px per height-map cell (0.18 m x 0.2 m)
  const double map_w = cell * kMapCellsX, map_h = cell * kMapCellsY * 0.55, row_h = map_h + 46;
  const double w = map_w + 40, h = 60 + row_h * static_cast<double>(rows.size()) + 30;
  Canvas c(static_cast<int>(w), static_cast<int>(h));
  c.colour(0x000000);
  char title[96];
  std::snprintf(title, sizeof title, "Top designs on their terrain (height map: white 0 m, darkest %.2f m)",
                TerrainDistribution::kMaxHeightCeiling_m);
  c.text(title, w / 2, 24, 15, 0.5);
  double legend_x = 20;
  for (Module m : {Module::kLeg, Module::kWheel, Module::kLegWheel, Module::kNone}) {
    cairo_new_sub_path(c.cr);
    cairo_arc(c.cr, legend_x + 6, 44, 6, 0, 2 * M_PI);
    c.colour(m == Module::kNone ? 0x999999 : module_colour(m));
    if (m == Module::kNone) cairo_stroke(c.cr);
    else cairo_fill(c.cr);
    c.colour(0x000000);
    c.text(module_name(m), legend_x + 16, 48, 11);
    legend_x += 90;
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double top = 60 + row_h * static_cast<double>(r);
    const HeightMap map = rasterize(rows[r].terrain);
    for (int iy = 0; iy < kMapCellsY; ++iy)
      for (int ix = 0; ix < kMapCellsX; ++ix) {
        c.height_colour(map[static_cast<std::size_t>(iy * kMapCellsX + ix)]);
        cairo_rectangle(c.cr, 20 + ix * cell, top + 18 + (kMapCellsY - 1 - iy) * cell * 0.55, cell + 0.5, cell * 0.55 + 0.5);
        cairo_fill(c.cr);
      }
    c.colour(0x000000);
    c.text(rows[r].caption, 20, top + 12, 12);
    const std::size_t n = rows[r].designs.size();
    for (std::size_t k = 0; k < n; ++k) {
      const double cx = 20 + map_w * (static_cast<double>(k) + 0.5) / static_cast<double>(std::max<std::size_t>(n, 1));
      const double cy = top + 18 + map_h / 2;
      draw_design(c, rows[r].designs[k].first, cx, cy - 6, 22);
      char label[64];
      std::snprintf(label, sizeof label, "%s  %.2f m", to_string(rows[r].designs[k].first).c_str(), rows[r].designs[k].second);
      c.colour(0x000000);
      c.text(label, cx, cy + 34, 12, 0.5);
    }
  }
  return c.png();
}

}  // namespace robogan::experiments
