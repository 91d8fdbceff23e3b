#include "experiments/render.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>

#include "experiments/canvas.hpp"
#include "experiments/plots.hpp"
#include "sim/j_identity.hpp"
#include "sim/robot_model.hpp"

namespace robogan::experiments {

namespace {

using P3 = std::array<double, 3>;

// World -> pixels for one view: x across, the other coordinate (y in the top view, z in the
// side view) up.
struct View {
  double left_px, base_px;  // pixel of x = x0 and of v = v0 (v grows upwards)
  double x0_m, v0_m, px_per_m;
  double x(double x_m) const { return left_px + (x_m - x0_m) * px_per_m; }
  double y(double v_m) const { return base_px - (v_m - v0_m) * px_per_m; }
};

P3 rotate(const std::array<double, 9>& R, double x, double y, double z) {
  return {R[0] * x + R[1] * y + R[2] * z, R[3] * x + R[4] * y + R[5] * z, R[6] * x + R[7] * y + R[8] * z};
}

struct Robot {
  const std::vector<sim::TracePoint>& points;
  const sim::TraceSnapshot& s;
  // Points of one port by kind (nullptr when the module has none).
  const P3* point(int port, sim::TracePoint::Kind kind) const {
    for (std::size_t i = 0; i < points.size(); ++i)
      if (points[i].port == port && points[i].kind == kind) return &s.points_m[i];
    return nullptr;
  }
};

// One robot in a view: `top` the view from above (x, y), else from the side (x, z).
void draw_robot(Canvas& c, const View& v, const Robot& r, bool top, double alpha) {
  const auto& R = r.s.chassis_rotation;
  const P3& o = r.s.chassis_m;
  auto to_px = [&](const P3& p, double* px, double* py) {
    *px = v.x(p[0]);
    *py = v.y(top ? p[1] : p[2]);
  };
  // The chassis box: its outline from above, or its long side.
  const double hx = sim::kChassisSizeX_m / 2, hy = sim::kChassisSizeY_m / 2, hz = sim::kChassisSizeZ_m / 2;
  const double corners[4][2] = {{hx, 1}, {-hx, 1}, {-hx, -1}, {hx, -1}};
  for (int k = 0; k < 4; ++k) {
    const P3 d = top ? rotate(R, corners[k][0], corners[k][1] * hy, 0) : rotate(R, corners[k][0], 0, corners[k][1] * hz);
    double px, py;
    to_px({o[0] + d[0], o[1] + d[1], o[2] + d[2]}, &px, &py);
    if (k == 0) cairo_move_to(c.cr, px, py);
    else cairo_line_to(c.cr, px, py);
  }
  cairo_close_path(c.cr);
  c.colour(0x555560, 0.55 * alpha);
  cairo_fill_preserve(c.cr);
  c.colour(0x222222, alpha);
  cairo_set_line_width(c.cr, 1.2);
  cairo_stroke(c.cr);
  for (int port = 0; port < kPortCount; ++port) {
    const P3* hip = r.point(port, sim::TracePoint::kHip);
    if (!hip) continue;
    Module m = Module::kNone;
    for (const auto& tp : r.points)
      if (tp.port == port) m = tp.module;
    c.colour(module_colour(m), alpha);
    cairo_set_line_width(c.cr, 3);
    double px, py;
    const P3* knee = r.point(port, sim::TracePoint::kKnee);
    const P3* foot = r.point(port, sim::TracePoint::kFoot);
    const P3* wheel = r.point(port, sim::TracePoint::kWheel);
    to_px(*hip, &px, &py);
    cairo_move_to(c.cr, px, py);
    if (knee) {
      to_px(*knee, &px, &py);
      cairo_line_to(c.cr, px, py);
    }
    if (foot || wheel) {
      to_px(foot ? *foot : *wheel, &px, &py);
      cairo_line_to(c.cr, px, py);
    }
    cairo_stroke(c.cr);
    if (foot) {
      to_px(*foot, &px, &py);
      cairo_arc(c.cr, px, py, std::max(2.0, sim::kFootRadius_m * v.px_per_m), 0, 2 * M_PI);
      cairo_fill(c.cr);
    }
    if (wheel) {
      to_px(*wheel, &px, &py);
      const double rad = sim::kWheelRadius_m * v.px_per_m;
      if (top) {
        // A disc seen from above: a bar across its axle (the chassis' y axis for a wheel, the
        // leg for a leg-wheel).
        P3 axle = rotate(R, 0, 1, 0);
        if (knee) axle = {(*knee)[0] - (*hip)[0], (*knee)[1] - (*hip)[1], 0};
        const double len = std::hypot(axle[0], axle[1]);
        const double ax = len > 1e-9 ? axle[0] / len : 0, ay = len > 1e-9 ? axle[1] / len : 1;
        cairo_set_line_width(c.cr, std::max(2.5, sim::kWheelWidth_m * v.px_per_m * 1.5));
        cairo_move_to(c.cr, px - ay * rad, py - ax * rad);
        cairo_line_to(c.cr, px + ay * rad, py + ax * rad);
        cairo_stroke(c.cr);
      } else {
        cairo_arc(c.cr, px, py, rad, 0, 2 * M_PI);
        cairo_set_line_width(c.cr, 2);
        cairo_stroke(c.cr);
      }
    }
  }
}

}  // namespace

RenderResult render_episode(const RenderRequest& req) {
  RenderResult out;
  out.j = sim::simulate(req.design, req.terrain, req.config);
  sim::EpisodeTrace trace;
  const double every_s = req.every_s > 0 ? req.every_s : std::max(req.config.dt_s, req.config.duration_s / 8);
  trace.snapshot_every_s = every_s;
  const std::unique_ptr<sim::Controller> controller = sim::make_controller(req.config);
  out.drawn = sim::simulate_episode(req.design, req.terrain, req.config, *controller, &trace);
  out.snapshots = static_cast<int>(trace.snapshots.size());

  // The x extent: from behind the start to past the farthest point reached.
  double x_hi = 0;
  for (const auto& p : trace.path) x_hi = std::max(x_hi, std::isfinite(p[1]) ? p[1] : 0.0);
  const double x0 = -1.0, x1 = std::min(22.0, std::max(x0 + 8.0, x_hi + 1.5));
  const double scale = std::min(140.0, 1280.0 / (x1 - x0));
  const double left = 56, right = 20, top_h = 4.0 * scale, side_lo = -0.05, side_hi = 0.75, side_h = (side_hi - side_lo) * scale;
  const double w = left + (x1 - x0) * scale + right;
  const double top_y = 48, side_y = top_y + top_h + 40, caption_y = side_y + side_h + 30;
  const double h = caption_y + 50;
  Canvas c(static_cast<int>(w), static_cast<int>(h));
  const View top{left, top_y + top_h, x0, -2.0, scale};
  const View side{left, side_y + side_h, x0, side_lo, scale};

  c.colour(0x000000);
  c.text(to_string(req.design) + " on " + req.terrain_label, w / 2, 24, 16, 0.5);
  c.text("from above (x forward, y left), course |y| < 2 m", left, top_y - 6, 11);
  c.text("from the side (x, z), blocks near the path", left, side_y - 6, 11);

  // Top view: ground, blocks, course edges, start line, path, robots.
  cairo_rectangle(c.cr, top.x(x0), top.y(2.0), (x1 - x0) * scale, top_h);
  c.colour(0xfbfaf6);
  cairo_fill(c.cr);
  cairo_save(c.cr);
  cairo_rectangle(c.cr, top.x(x0), top.y(2.0), (x1 - x0) * scale, top_h);
  cairo_clip(c.cr);
  for (const Block& b : req.terrain.blocks) {
    if (b.x_m + b.size_x_m / 2 < x0 || b.x_m - b.size_x_m / 2 > x1 || b.height_m <= 0) continue;
    c.height_colour(b.height_m);
    cairo_rectangle(c.cr, top.x(b.x_m - b.size_x_m / 2), top.y(b.y_m + b.size_y_m / 2), b.size_x_m * scale, b.size_y_m * scale);
    cairo_fill(c.cr);
  }
  cairo_restore(c.cr);
  c.colour(0x777777);
  const double dash[] = {6, 4};
  cairo_set_dash(c.cr, dash, 2, 0);
  c.line(top.x(x0), top.y(2.0), top.x(x1), top.y(2.0), 1);
  c.line(top.x(x0), top.y(-2.0), top.x(x1), top.y(-2.0), 1);
  c.line(top.x(0), top.y(2.0), top.x(0), top.y(-2.0), 1);
  cairo_set_dash(c.cr, nullptr, 0, 0);
  for (double x = std::ceil(x0); x <= x1; x += 1.0) {
    c.colour(0x000000);
    c.line(top.x(x), top.y(-2.0), top.x(x), top.y(-2.0) + 4, 1);
    c.text(std::to_string(static_cast<int>(x)), top.x(x), top.y(-2.0) + 15, 10, 0.5);
    c.line(side.x(x), side.y(side_lo), side.x(x), side.y(side_lo) + 4, 1);
    c.text(std::to_string(static_cast<int>(x)) + (x == std::ceil(x0) ? " m" : ""), side.x(x), side.y(side_lo) + 15, 10, 0.5);
  }
  for (double y : {-2.0, -1.0, 0.0, 1.0, 2.0}) {
    c.colour(0x000000);
    c.text(std::to_string(static_cast<int>(y)), left - 6, top.y(y) + 4, 10, 1);
  }

  // Side view: ground, the blocks the path passes near, the same robots.
  cairo_rectangle(c.cr, side.x(x0), side.y(side_hi), (x1 - x0) * scale, side_h);
  c.colour(0xfbfaf6);
  cairo_fill(c.cr);
  auto path_y_at = [&trace](double x) {
    double best = 1e9, y = 0;
    for (const auto& p : trace.path)
      if (std::abs(p[1] - x) < best) best = std::abs(p[1] - x), y = p[2];
    return y;
  };
  cairo_save(c.cr);
  cairo_rectangle(c.cr, side.x(x0), side.y(side_hi), (x1 - x0) * scale, side_h);
  cairo_clip(c.cr);
  for (const Block& b : req.terrain.blocks) {
    if (b.x_m + b.size_x_m / 2 < x0 || b.x_m - b.size_x_m / 2 > x1 || b.height_m <= 0) continue;
    const double reach_m = 0.6;  // about the robot's half width with legs out
    if (std::abs(b.y_m - path_y_at(std::clamp(b.x_m, 0.0, x_hi))) > b.size_y_m / 2 + reach_m) continue;
    c.height_colour(b.height_m);
    cairo_rectangle(c.cr, side.x(b.x_m - b.size_x_m / 2), side.y(b.height_m), b.size_x_m * scale, b.height_m * scale);
    cairo_fill_preserve(c.cr);
    c.colour(0x888888);
    cairo_set_line_width(c.cr, 0.8);
    cairo_stroke(c.cr);
  }
  cairo_restore(c.cr);
  c.colour(0x444444);
  c.line(side.x(x0), side.y(0), side.x(x1), side.y(0), 1.2);

  // The chassis' path in both views.
  for (const View* view : {&top, &side}) {
    c.colour(0xaa3377);
    cairo_set_line_width(c.cr, 2);
    bool first = true;
    for (const auto& p : trace.path) {
      const double px = view->x(p[1]), py = view->y(view == &top ? p[2] : p[3]);
      if (first) cairo_move_to(c.cr, px, py);
      else cairo_line_to(c.cr, px, py);
      first = false;
    }
    cairo_stroke(c.cr);
  }
  const std::size_t n = trace.snapshots.size();
  double labelled_x = -1e9;
  for (std::size_t k = 0; k < n; ++k) {
    const double alpha = n > 1 ? 0.35 + 0.65 * static_cast<double>(k) / static_cast<double>(n - 1) : 1.0;
    const Robot r{trace.points, trace.snapshots[k]};
    draw_robot(c, top, r, true, alpha);
    draw_robot(c, side, r, false, alpha);
    // Times above the robots, where they do not crowd the last one written.
    const double cx = trace.snapshots[k].chassis_m[0];
    if (std::abs(cx - labelled_x) * scale < 34) continue;
    labelled_x = cx;
    char t[32];
    std::snprintf(t, sizeof t, "%.1f s", trace.snapshots[k].t_s);
    c.colour(0x000000, alpha);
    c.text(t, top.x(cx), top.y(trace.snapshots[k].chassis_m[1]) - 0.45 * scale, 10, 0.5);
  }

  char line1[320], line2[320];
  std::snprintf(line1, sizeof line1, "J = %.3f m, stop: %s after %.1f s   (%s)", out.j.distance_m, sim::stop_reason_name(out.j.reason),
                static_cast<double>(out.j.sim_time_s), sim::j_identity(req.config).c_str());
  std::snprintf(line2, sizeof line2, "drawn: the design on the terrain from the centre start, %.3f m, %s after %.1f s; robot every %.1f s, earlier lighter",
                out.drawn.distance_m, sim::stop_reason_name(out.drawn.reason), static_cast<double>(out.drawn.sim_time_s), every_s);
  c.colour(0x000000);
  c.text(line1, left, caption_y, 13);
  c.text(line2, left, caption_y + 19, 11);
  c.text("legs red, wheels blue, leg-wheels teal, chassis grey, its path purple; blocks darker when higher (darkest 0.22 m)", left,
         caption_y + 35, 11);
  out.png = c.png();
  return out;
}

}  // namespace robogan::experiments
