// A small plotting canvas over fastshade::Image for `fastshade brdf --plot`: antialiased
// thick lines, text in an embedded 5x7 bitmap font, and panels with linear or log axes,
// ticks, grid and a legend.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "fastshade/image.h"

namespace fastshade::cli::plot {

struct Rgb {
  float r, g, b;  // [0, 1]
};

class Canvas {
 public:
  Canvas(int width, int height, Rgb background = {1, 1, 1});
  const Image& image() const { return image_; }

  // Blends `c` with coverage alpha in [0, 1] into pixel (x, y).
  void Blend(int x, int y, Rgb c, float alpha);
  void FillRect(int x0, int y0, int x1, int y1, Rgb c);
  // An antialiased line of the given width (pixels); dash > 0 draws dashes that long.
  void Line(double x0, double y0, double x1, double y1, Rgb c, double width = 1.5, double dash = 0);
  // Text with its top-left at (x, y); scale multiplies the 5x7 glyphs (6 px advance).
  void Text(int x, int y, const std::string& text, Rgb c, int scale = 2);
  static int TextWidth(const std::string& text, int scale = 2) { return int(text.size()) * 6 * scale; }
  // Text rotated by 90 degrees (reading bottom to top), its left end at (x, y) bottom.
  void TextVertical(int x, int y, const std::string& text, Rgb c, int scale = 2);

 private:
  Image image_;
};

struct Series {
  std::string label;  // empty: not in the legend
  Rgb color{0, 0, 0};
  std::vector<double> x, y;
  double width = 1.8;
  double dash = 0;

  Series() = default;
  Series(std::string l, Rgb c, std::vector<double> xs = {}, std::vector<double> ys = {}, double w = 1.8,
         double d = 0)
      : label(std::move(l)), color(c), x(std::move(xs)), y(std::move(ys)), width(w), dash(d) {}
};

struct Panel {
  int x0, y0, x1, y1;  // the plot area in pixels (axes drawn around it)
  double xmin, xmax, ymin, ymax;
  bool logX = false, logY = false;
  Panel(int ax0, int ay0, int ax1, int ay1, double xlo, double xhi, double ylo, double yhi, bool lx = false,
        bool ly = false)
      : x0(ax0), y0(ay0), x1(ax1), y1(ay1), xmin(xlo), xmax(xhi), ymin(ylo), ymax(yhi), logX(lx), logY(ly) {}
  std::string title, xlabel, ylabel;
  std::vector<Series> series;
  int legendX = -1;  // legend's left edge; -1: inside the top-right corner of the area
};

// Draws axes, grid, ticks with labels, titles, every series clipped to the area, a legend.
void DrawPanel(Canvas& canvas, const Panel& panel);

}  // namespace fastshade::cli::plot
