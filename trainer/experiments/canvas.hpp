// The report's and render's cairo canvas (internal to trainer/experiments): a white ARGB image,
// PNG bytes out, colours as 0xRRGGBB, anchored text.
#pragma once

#include <cairo.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "robogan/terrain.hpp"

namespace robogan::experiments {

struct Canvas {
  cairo_surface_t* surface;
  cairo_t* cr;
  Canvas(int w, int h) : surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h)), cr(cairo_create(surface)) {
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  }
  ~Canvas() {
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
  }
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  std::string png() {
    std::string out;
    const cairo_status_t s = cairo_surface_write_to_png_stream(
        surface,
        [](void* closure, const unsigned char* data, unsigned int length) {
          static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
          return CAIRO_STATUS_SUCCESS;
        },
        &out);
    if (s != CAIRO_STATUS_SUCCESS) throw std::runtime_error(std::string("cairo: ") + cairo_status_to_string(s));
    return out;
  }
  void colour(std::uint32_t rgb, double alpha = 1) {
    cairo_set_source_rgba(cr, ((rgb >> 16) & 255) / 255.0, ((rgb >> 8) & 255) / 255.0, (rgb & 255) / 255.0, alpha);
  }
  // Text anchored at (x, y): ax = 0 left, 0.5 centre, 1 right.
  void text(const std::string& s, double x, double y, double size, double ax = 0, double angle = 0) {
    cairo_save(cr);
    cairo_set_font_size(cr, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr, s.c_str(), &e);
    cairo_translate(cr, x, y);
    cairo_rotate(cr, angle);
    cairo_move_to(cr, -ax * e.x_advance, 0);
    cairo_show_text(cr, s.c_str());
    cairo_restore(cr);
  }
  // A block's or height-map cell's shade: white ground, darker with height, on one scale for
  // every terrain (darkest at the distribution's highest block).
  void height_colour(double height_m) {
    const double v = 1 - 0.75 * std::min(1.0, height_m / TerrainDistribution::kMaxHeightCeiling_m);
    cairo_set_source_rgb(cr, v, v, 0.85 * v + 0.15);
  }
  void line(double x0, double y0, double x1, double y1, double width) {
    cairo_set_line_width(cr, width);
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x1, y1);
    cairo_stroke(cr);
  }
};

}  // namespace robogan::experiments
