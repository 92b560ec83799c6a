// Canvas and panels of plot.h. The 5x7 glyphs below were drawn for fastshade (public
// domain); upper-case letters are drawn as lower case.
#include "plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace fastshade::cli::plot {
namespace {

struct Glyph {
  char c;
  const char* rows[7];
};

// clang-format off
const Glyph kFont[] = {
  {' ', {".....", ".....", ".....", ".....", ".....", ".....", "....."}},
  {'0', {".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###."}},
  {'1', {"..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."}},
  {'2', {".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####"}},
  {'3', {"#####", "...#.", "..#..", "...#.", "....#", "#...#", ".###."}},
  {'4', {"...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."}},
  {'5', {"#####", "#....", "####.", "....#", "....#", "#...#", ".###."}},
  {'6', {"..##.", ".#...", "#....", "####.", "#...#", "#...#", ".###."}},
  {'7', {"#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#..."}},
  {'8', {".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."}},
  {'9', {".###.", "#...#", "#...#", ".####", "....#", "...#.", ".##.."}},
  {'a', {".....", ".....", ".###.", "....#", ".####", "#...#", ".####"}},
  {'b', {"#....", "#....", "#.##.", "##..#", "#...#", "#...#", "####."}},
  {'c', {".....", ".....", ".###.", "#....", "#....", "#...#", ".###."}},
  {'d', {"....#", "....#", ".##.#", "#..##", "#...#", "#...#", ".####"}},
  {'e', {".....", ".....", ".###.", "#...#", "#####", "#....", ".###."}},
  {'f', {"..##.", ".#..#", ".#...", "###..", ".#...", ".#...", ".#..."}},
  {'g', {".....", ".####", "#...#", "#...#", ".####", "....#", ".###."}},
  {'h', {"#....", "#....", "#.##.", "##..#", "#...#", "#...#", "#...#"}},
  {'i', {"..#..", ".....", ".##..", "..#..", "..#..", "..#..", ".###."}},
  {'j', {"...#.", ".....", "..##.", "...#.", "...#.", "#..#.", ".##.."}},
  {'k', {"#....", "#....", "#..#.", "#.#..", "##...", "#.#..", "#..#."}},
  {'l', {".##..", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."}},
  {'m', {".....", ".....", "##.#.", "#.#.#", "#.#.#", "#...#", "#...#"}},
  {'n', {".....", ".....", "#.##.", "##..#", "#...#", "#...#", "#...#"}},
  {'o', {".....", ".....", ".###.", "#...#", "#...#", "#...#", ".###."}},
  {'p', {".....", ".....", "####.", "#...#", "####.", "#....", "#...."}},
  {'q', {".....", ".....", ".##.#", "#..##", ".####", "....#", "....#"}},
  {'r', {".....", ".....", "#.##.", "##..#", "#....", "#....", "#...."}},
  {'s', {".....", ".....", ".###.", "#....", ".###.", "....#", "####."}},
  {'t', {".#...", ".#...", "###..", ".#...", ".#...", ".#..#", "..##."}},
  {'u', {".....", ".....", "#...#", "#...#", "#...#", "#..##", ".##.#"}},
  {'v', {".....", ".....", "#...#", "#...#", "#...#", ".#.#.", "..#.."}},
  {'w', {".....", ".....", "#...#", "#...#", "#.#.#", "#.#.#", ".#.#."}},
  {'x', {".....", ".....", "#...#", ".#.#.", "..#..", ".#.#.", "#...#"}},
  {'y', {".....", ".....", "#...#", "#...#", ".####", "....#", ".###."}},
  {'z', {".....", ".....", "#####", "...#.", "..#..", ".#...", "#####"}},
  {'.', {".....", ".....", ".....", ".....", ".....", ".##..", ".##.."}},
  {',', {".....", ".....", ".....", ".....", ".##..", "..#..", ".#..."}},
  {'-', {".....", ".....", ".....", "#####", ".....", ".....", "....."}},
  {'+', {".....", "..#..", "..#..", "#####", "..#..", "..#..", "....."}},
  {'=', {".....", ".....", "#####", ".....", "#####", ".....", "....."}},
  {'(', {"...#.", "..#..", ".#...", ".#...", ".#...", "..#..", "...#."}},
  {')', {".#...", "..#..", "...#.", "...#.", "...#.", "..#..", ".#..."}},
  {':', {".....", ".##..", ".##..", ".....", ".##..", ".##..", "....."}},
  {'/', {".....", "....#", "...#.", "..#..", ".#...", "#....", "....."}},
  {'^', {"..#..", ".#.#.", "#...#", ".....", ".....", ".....", "....."}},
  {'_', {".....", ".....", ".....", ".....", ".....", ".....", "#####"}},
  {'%', {"##...", "##..#", "...#.", "..#..", ".#...", "#..##", "...##"}},
  {'*', {".....", "..#..", "#.#.#", ".###.", "#.#.#", "..#..", "....."}},
  {'<', {"...#.", "..#..", ".#...", "#....", ".#...", "..#..", "...#."}},
  {'>', {".#...", "..#..", "...#.", "....#", "...#.", "..#..", ".#..."}},
  {'[', {".###.", ".#...", ".#...", ".#...", ".#...", ".#...", ".###."}},
  {']', {".###.", "...#.", "...#.", "...#.", "...#.", "...#.", ".###."}},
  {'|', {"..#..", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."}},
};
// clang-format on

const Glyph* FindGlyph(char c) {
  if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
  for (const Glyph& g : kFont)
    if (g.c == c) return &g;
  return nullptr;
}

uint8_t ToByte(float v) { return uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }

// Tick positions: "nice" steps (1, 2, 5 x 10^k) for linear axes, decades for log axes.
std::vector<double> Ticks(double lo, double hi, bool log) {
  std::vector<double> t;
  if (log) {
    for (int e = int(std::floor(std::log10(lo) + 1e-9)); e <= int(std::ceil(std::log10(hi) - 1e-9)); ++e) {
      const double v = std::pow(10.0, e);
      if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) t.push_back(v);
    }
    return t;
  }
  const double raw = (hi - lo) / 6;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double step = (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step)
    t.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  return t;
}

std::string TickLabel(double v, bool log) {
  char buf[32];
  if (log) {
    const int e = int(std::lround(std::log10(v)));
    if (e >= 0 && e <= 4) std::snprintf(buf, sizeof buf, "%d", int(std::lround(v)));
    else std::snprintf(buf, sizeof buf, "1e%d", e);
  } else {
    std::snprintf(buf, sizeof buf, "%g", v);
  }
  return buf;
}

}  // namespace

Canvas::Canvas(int width, int height, Rgb background) : image_(width, height) {
  FillRect(0, 0, width, height, background);
}

void Canvas::Blend(int x, int y, Rgb c, float alpha) {
  if (x < 0 || y < 0 || x >= image_.width || y >= image_.height || alpha <= 0) return;
  alpha = std::min(alpha, 1.0f);
  uint8_t* p = image_.Pixel(x, y);
  const float src[3] = {c.r, c.g, c.b};
  for (int i = 0; i < 3; ++i) p[i] = ToByte(p[i] / 255.0f * (1 - alpha) + src[i] * alpha);
}

void Canvas::FillRect(int x0, int y0, int x1, int y1, Rgb c) {
  for (int y = std::max(0, y0); y < std::min(y1, image_.height); ++y)
    for (int x = std::max(0, x0); x < std::min(x1, image_.width); ++x) {
      uint8_t* p = image_.Pixel(x, y);
      p[0] = ToByte(c.r), p[1] = ToByte(c.g), p[2] = ToByte(c.b);
    }
}

// Coverage of each pixel near the segment from its distance to the segment (a capsule of
// half-width w/2, one pixel of falloff); dashes by the arc length along the segment.
void Canvas::Line(double x0, double y0, double x1, double y1, Rgb c, double width, double dash) {
  const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
  const double hw = width / 2;
  const int xa = int(std::floor(std::min(x0, x1) - hw - 1)), xb = int(std::ceil(std::max(x0, x1) + hw + 1));
  const int ya = int(std::floor(std::min(y0, y1) - hw - 1)), yb = int(std::ceil(std::max(y0, y1) + hw + 1));
  for (int y = std::max(0, ya); y <= std::min(yb, image_.height - 1); ++y)
    for (int x = std::max(0, xa); x <= std::min(xb, image_.width - 1); ++x) {
      const double px = x + 0.5 - x0, py = y + 0.5 - y0;
      const double s = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
      if (dash > 0 && std::fmod(s * std::sqrt(len2), 2 * dash) > dash) continue;
      const double ex = px - s * dx, ey = py - s * dy;
      const double d = std::sqrt(ex * ex + ey * ey);
      const float a = float(std::clamp(hw + 0.5 - d, 0.0, 1.0));
      // Max rather than sum, so joints of consecutive segments do not darken.
      if (a > 0) {
        uint8_t* p = image_.Pixel(x, y);
        const float target[3] = {c.r, c.g, c.b};
        // Blend only towards the line colour as far as this coverage asks.
        for (int i = 0; i < 3; ++i) {
          const float cur = p[i] / 255.0f;
          const float want = cur * (1 - a) + target[i] * a;
          p[i] = ToByte(std::abs(want - target[i]) < std::abs(cur - target[i]) ? want : cur);
        }
      }
    }
}

void Canvas::Text(int x, int y, const std::string& text, Rgb c, int scale) {
  for (size_t i = 0; i < text.size(); ++i) {
    const Glyph* g = FindGlyph(text[i]);
    if (!g) g = FindGlyph('*');
    for (int r = 0; r < 7; ++r)
      for (int col = 0; col < 5; ++col)
        if (g->rows[r][col] == '#')
          for (int sy = 0; sy < scale; ++sy)
            for (int sx = 0; sx < scale; ++sx) Blend(x + int(i) * 6 * scale + col * scale + sx, y + r * scale + sy, c, 1);
  }
}

void Canvas::TextVertical(int x, int y, const std::string& text, Rgb c, int scale) {
  for (size_t i = 0; i < text.size(); ++i) {
    const Glyph* g = FindGlyph(text[i]);
    if (!g) g = FindGlyph('*');
    for (int r = 0; r < 7; ++r)
      for (int col = 0; col < 5; ++col)
        if (g->rows[r][col] == '#')
          for (int sy = 0; sy < scale; ++sy)
            for (int sx = 0; sx < scale; ++sx)
              Blend(x + r * scale + sy, y - int(i) * 6 * scale - col * scale - sx, c, 1);
  }
}

void DrawPanel(Canvas& cv, const Panel& p) {
  const Rgb black{0, 0, 0}, grid{0.88f, 0.88f, 0.88f}, grey{0.35f, 0.35f, 0.35f};
  auto fx = [&](double v) {
    const double a = p.logX ? std::log10(v) : v, lo = p.logX ? std::log10(p.xmin) : p.xmin,
                 hi = p.logX ? std::log10(p.xmax) : p.xmax;
    return p.x0 + (a - lo) / (hi - lo) * (p.x1 - p.x0);
  };
  auto fy = [&](double v) {
    const double a = p.logY ? std::log10(std::max(v, 1e-300)) : v, lo = p.logY ? std::log10(p.ymin) : p.ymin,
                 hi = p.logY ? std::log10(p.ymax) : p.ymax;
    return p.y1 - (a - lo) / (hi - lo) * (p.y1 - p.y0);
  };
  // Grid and ticks.
  for (double t : Ticks(p.xmin, p.xmax, p.logX)) {
    const double x = fx(t);
    cv.Line(x, p.y0, x, p.y1, grid, 1);
    cv.Line(x, p.y1, x, p.y1 + 6, black, 1.2);
    const std::string s = TickLabel(t, p.logX);
    cv.Text(int(x) - Canvas::TextWidth(s) / 2, p.y1 + 10, s, black);
  }
  for (double t : Ticks(p.ymin, p.ymax, p.logY)) {
    const double y = fy(t);
    cv.Line(p.x0, y, p.x1, y, grid, 1);
    cv.Line(p.x0 - 6, y, p.x0, y, black, 1.2);
    const std::string s = TickLabel(t, p.logY);
    cv.Text(p.x0 - 10 - Canvas::TextWidth(s), int(y) - 7, s, black);
  }
  if (p.ymin < 0 && p.ymax > 0 && !p.logY) cv.Line(p.x0, fy(0), p.x1, fy(0), grey, 1);
  // Series, clipped to the plot area by sampling the segments inside it.
  for (const Series& s : p.series) {
    for (size_t i = 0; i + 1 < s.x.size(); ++i) {
      double xa = fx(s.x[i]), ya = fy(s.y[i]), xb = fx(s.x[i + 1]), yb = fy(s.y[i + 1]);
      if (!std::isfinite(ya) || !std::isfinite(yb)) continue;
      // Clip in y (x is inside by construction): Liang-Barsky on the two y limits.
      double t0 = 0, t1 = 1;
      const double dy = yb - ya;
      for (const auto& [lim, sign] : {std::pair<double, double>{double(p.y0), -1}, {double(p.y1), 1}}) {
        // inside: sign * (y - lim) <= 0
        const double num = sign * (lim - ya), den = sign * dy;
        if (den == 0) {
          if (num < 0) t0 = 2;
        } else if (den > 0) {
          t1 = std::min(t1, num / den);
        } else {
          t0 = std::max(t0, num / den);
        }
      }
      if (t0 > t1) continue;
      const double cxa = xa + (xb - xa) * t0, cya = ya + dy * t0, cxb = xa + (xb - xa) * t1, cyb = ya + dy * t1;
      cv.Line(cxa, cya, cxb, cyb, s.color, s.width, s.dash);
    }
  }
  // Frame, titles.
  cv.Line(p.x0, p.y0, p.x1, p.y0, black, 1.2);
  cv.Line(p.x0, p.y1, p.x1, p.y1, black, 1.2);
  cv.Line(p.x0, p.y0, p.x0, p.y1, black, 1.2);
  cv.Line(p.x1, p.y0, p.x1, p.y1, black, 1.2);
  cv.Text((p.x0 + p.x1) / 2 - Canvas::TextWidth(p.title) / 2, p.y0 - 26, p.title, black);
  cv.Text((p.x0 + p.x1) / 2 - Canvas::TextWidth(p.xlabel) / 2, p.y1 + 34, p.xlabel, black);
  cv.TextVertical(p.x0 - 92, (p.y0 + p.y1) / 2 + Canvas::TextWidth(p.ylabel) / 2, p.ylabel, black);
  // Legend.
  std::vector<const Series*> entries;  // series without a label stay out of the legend
  size_t widest = 0;
  for (const Series& s : p.series)
    if (!s.label.empty()) entries.push_back(&s), widest = std::max(widest, s.label.size());
  if (entries.empty()) return;
  const int lw = 44 + Canvas::TextWidth(std::string(widest, 'x')), lh = 10 + 20 * int(entries.size());
  const int lx = p.legendX >= 0 ? p.legendX : p.x1 - lw - 10, ly = p.legendX >= 0 ? p.y0 : p.y0 + 10;
  cv.FillRect(lx, ly, lx + lw, ly + lh, {1, 1, 1});
  cv.Line(lx, ly, lx + lw, ly, grey, 1);
  cv.Line(lx, ly + lh, lx + lw, ly + lh, grey, 1);
  cv.Line(lx, ly, lx, ly + lh, grey, 1);
  cv.Line(lx + lw, ly, lx + lw, ly + lh, grey, 1);
  for (size_t i = 0; i < entries.size(); ++i) {
    const int y = ly + 14 + 20 * int(i);
    cv.Line(lx + 8, y, lx + 34, y, entries[i]->color, entries[i]->width + 0.5, entries[i]->dash);
    cv.Text(lx + 40, y - 7, entries[i]->label, black);
  }
}

}  // namespace fastshade::cli::plot
