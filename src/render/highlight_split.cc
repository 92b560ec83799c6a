#include "render/highlight_split.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "shade/highlight.h"

namespace fastshade::render {
namespace {

using raster::TriangleSetup;
using shade::Dir3;

constexpr int64_t kSub = raster::kSubpixel;
constexpr int64_t kHalf = kSub / 2;
// A split point lies at least this far (pixels) from both ends of its edge, an inner point
// at least this far inside every edge of its triangle: closer, the vertex or the edge
// already shows the peak within about a pixel, and the pieces would be slivers.
constexpr double kMinEdgeOffsetPx = 1.0;
constexpr double kMinInsidePx = 0.5;
// A piece's region (its three edge lines) may put a corner at most this far from the
// piece's own snapped vertex (the split points are snapped off their parent's edge line
// by up to 1/512 pixel, and a line through one meets that edge line a little away).
constexpr double kMaxCornerShiftPx = 1.0;

// One vertex of the pieces.
struct Vtx {
  float x = 0, y = 0;    // screen position, pixels
  int64_t X = 0, Y = 0;  // snapped as SetupTriangle snaps: 1/256 pixel
  double q = 1;          // 1/w, affine in screen space
  Dir3 n;                // the normal as Phong interpolates it there (not unit)
  Vec3 color;            // the lit intensity of the side shaded
  // The same by the full model: what the decisions to split compare, so that adaptive
  // shading (whose colours differ by less than half a level) never splits differently.
  Vec3 full;
  int generation = 0;    // 0: a vertex of the input triangle; a split point: its edge's + 1
};

void Snap(Vtx* v) {
  v->X = std::lrint(double(v->x) * kSub);
  v->Y = std::lrint(double(v->y) * kSub);
}

// Setup's edge function from a to b (src/raster/setup.cc), exact in 1/256 units:
// A·x + B·y + C, positive inside a triangle in setup's vertex order.
struct Line {
  int64_t A = 0, B = 0, C = 0;
  bool topLeft = false;
};

Line MakeLine(const Vtx& a, const Vtx& b) {
  Line l;
  l.A = a.Y - b.Y;
  l.B = b.X - a.X;
  l.C = -(l.A * a.X + l.B * a.Y);
  l.topLeft = l.A > 0 || (l.A == 0 && l.B > 0);
  return l;
}

void StoreEdge(const Line& l, int i, raster::EdgeSetup* e) {
  e->e00[i] = l.A * kHalf + l.B * kHalf + l.C - (l.topLeft ? 0 : 1);
  e->stepX[i] = l.A * kSub;
  e->stepY[i] = l.B * kSub;
}

int64_t Area2(const Vtx& a, const Vtx& b, const Vtx& c) {
  return (b.X - a.X) * (c.Y - a.Y) - (c.X - a.X) * (b.Y - a.Y);
}

// A triangle to shade or split: its vertices in setup's order (Area2 > 0) and the lines of
// its region, e[i] running from v[i+1] to v[i+2]. A piece's region is the intersection of
// its three lines, which are its parent's where it lies on the parent's boundary.
struct Work {
  Vtx v[3];
  Line e[3];
};

// Where lines e[j+1] and e[j+2] meet: corner j of the region, in pixels.
bool Corner(const Work& w, int j, double* x, double* y) {
  const Line& a = w.e[(j + 1) % 3];
  const Line& b = w.e[(j + 2) % 3];
  const __int128 det = __int128(a.A) * b.B - __int128(b.A) * a.B;
  if (det == 0) return false;
  const __int128 nx = __int128(a.B) * b.C - __int128(b.B) * a.C;
  const __int128 ny = __int128(b.A) * a.C - __int128(a.A) * b.C;
  *x = double(nx) / double(det) / double(kSub);
  *y = double(ny) / double(det) / double(kSub);
  return true;
}

struct Ctx {
  const FrameShading* s = nullptr;
  const shade::FrameMaterial* m = nullptr;
  const float* cut = nullptr;  // adaptive cutoffs of the material, or null
  float sign = 1;              // -1: a back face, lit with the flipped normal
  bool perspective = false;
  const TriangleSetup* parent = nullptr;
  SetupList* out = nullptr;
  std::vector<PieceVertices>* record = nullptr;
  int pieces = 1;  // pieces the triangle has if splitting stopped now
};

// The lighting of normal n (not unit) with the frame's adaptive cutoffs, or the full model.
Vec3 Light(const Ctx& c, Dir3 n, bool full = false) {
  const double l = NormD(n);
  const Vec3 u = l > 0.0 ? Vec3{float(n.x / l), float(n.y / l), float(n.z / l)} : Vec3{};
  return shade::ShadeBlinnPhong(u * c.sign, *c.m, c.s->lights.data(), int(c.s->lights.size()), full ? nullptr : c.cut);
}

void LightVertex(const Ctx& c, Vtx* v) {
  v->full = Light(c, v->n, true);
  v->color = c.cut ? Light(c, v->n) : v->full;
}

Vec3 LerpColor(Vec3 a, Vec3 b, double t) {
  return {float(a.x + t * (b.x - a.x)), float(a.y + t * (b.y - a.y)), float(a.z + t * (b.z - a.z))};
}

double ErrorLevels(Vec3 exact, Vec3 interpolated) {
  return 255.0 * std::max({std::abs(double(exact.x) - interpolated.x), std::abs(double(exact.y) - interpolated.y),
                           std::abs(double(exact.z) - interpolated.z)});
}

// Light l's specular term in levels (max over the channels) at N̂·H = t.
double SpecularLevels(const Ctx& c, int l, double t) {
  const Vec3 col = c.s->lights[l].color, ks = c.m->ks;
  const double k = 255.0 * std::max({double(col.x) * ks.x, double(col.y) * ks.y, double(col.z) * ks.z});
  return k * double(shade::SpecularTerm(*c.m, float(std::max(0.0, t))));
}

// Screen parameter of normal parameter u on the edge a -> b: the same with affine
// interpolation; with perspective the normal (and Gouraud's colour) is linear in the 3D
// parameter, s = u·q_a / ((1 − u)·q_b + u·q_a).
double ScreenParam(const Ctx& c, const Vtx& a, const Vtx& b, double u) {
  return c.perspective ? u * a.q / ((1.0 - u) * b.q + u * a.q) : u;
}

Vtx PointOnEdge(const Ctx& c, const Vtx& a, const Vtx& b, double u, double s) {
  Vtx p;
  p.x = float(double(a.x) + s * (double(b.x) - double(a.x)));
  p.y = float(double(a.y) + s * (double(b.y) - double(a.y)));
  p.q = a.q + s * (b.q - a.q);
  p.n = shade::Lerp(a.n, b.n, u);
  LightVertex(c, &p);
  p.generation = std::max(a.generation, b.generation) + 1;
  Snap(&p);
  return p;
}

// Whether and where to split the edge a -> b. A function of (a, b) alone, and the callers
// pass the two ends in a fixed order (SplitEdge), so the two triangles that share the
// edge decide the same. Candidates: each light's §4 peak inside the edge, preferred, and
// the midpoint (the shape of the highlight once its peak is a vertex); a split needs the
// error there above the tolerance and some light's specular term able to reach it.
bool EdgeSplitOrdered(const Ctx& c, const Vtx& a, const Vtx& b, Vtx* out) {
  if (std::max(a.generation, b.generation) >= kHighlightMaxDepth) return false;
  const double dx = double(b.x) - a.x, dy = double(b.y) - a.y;
  const double len = std::sqrt(dx * dx + dy * dy);  // not std::hypot: slow, and nothing overflows here
  if (!(len >= 2.0 * kMinEdgeOffsetPx)) return false;
  const int nl = int(c.s->lights.size());
  const Dir3 na = shade::ScaleD(a.n, c.sign), nb = shade::ScaleD(b.n, c.sign);
  // The peaks of up to kStored lights stay on the stack; more lights are analysed again in
  // the second loop instead of stored.
  constexpr int kStored = 8;
  shade::EdgePeak peaks[kStored];
  double reach = 0;
  for (int l = 0; l < nl; ++l) {
    const shade::EdgePeak p = shade::MaxAlongEdge(na, nb, shade::ToDir(c.s->lights[l].H));
    if (l < kStored) peaks[l] = p;
    reach += SpecularLevels(c, l, p.value);
  }
  if (!(reach > kHighlightToleranceLevels)) return false;  // no highlight on this edge
  double bestPeakErr = kHighlightToleranceLevels, bestPeakU = -1;
  for (int l = 0; l < nl; ++l) {
    const shade::EdgePeak p = l < kStored ? peaks[l] : shade::MaxAlongEdge(na, nb, shade::ToDir(c.s->lights[l].H));
    if (!p.interior) continue;
    const double s = ScreenParam(c, a, b, p.u);
    if (!(s * len >= kMinEdgeOffsetPx && (1.0 - s) * len >= kMinEdgeOffsetPx)) continue;
    const double err = ErrorLevels(Light(c, shade::Lerp(a.n, b.n, p.u), true), LerpColor(a.full, b.full, p.u));
    if (err > bestPeakErr) bestPeakErr = err, bestPeakU = p.u;
  }
  if (bestPeakU >= 0.0) {
    *out = PointOnEdge(c, a, b, bestPeakU, ScreenParam(c, a, b, bestPeakU));
    return true;
  }
  const double s = 0.5;
  const double u = c.perspective ? s * b.q / ((1.0 - s) * a.q + s * b.q) : s;
  const Vtx mid = PointOnEdge(c, a, b, u, s);
  if (!(ErrorLevels(mid.full, LerpColor(a.full, b.full, u)) > kHighlightToleranceLevels)) return false;
  *out = mid;
  return true;
}

bool SplitEdge(const Ctx& c, const Vtx& a, const Vtx& b, Vtx* out) {
  const bool ordered = a.x < b.x || (a.x == b.x && a.y <= b.y);
  return ordered ? EdgeSplitOrdered(c, a, b, out) : EdgeSplitOrdered(c, b, a, out);
}

// The point of barycentric β (in the normal's parameter) of w, if it lies at least
// kMinInsidePx inside every line of w.
bool InnerPoint(const Ctx& c, const Work& w, const double beta[3], Vtx* out) {
  double sigma[3];  // screen barycentrics: β, or β_i / q_i normalized with perspective
  double sum = 0;
  for (int i = 0; i < 3; ++i) sum += sigma[i] = c.perspective ? beta[i] / w.v[i].q : beta[i];
  if (!(sum > 0.0)) return false;
  Vtx p;
  double x = 0, y = 0;
  p.q = 0;
  for (int i = 0; i < 3; ++i) {
    const double si = sigma[i] / sum;
    x += si * w.v[i].x, y += si * w.v[i].y, p.q += si * w.v[i].q;
    p.n = shade::AddD(p.n, shade::ScaleD(w.v[i].n, beta[i]));
  }
  p.x = float(x), p.y = float(y);
  p.generation = std::max({w.v[0].generation, w.v[1].generation, w.v[2].generation}) + 1;
  if (p.generation > kHighlightMaxDepth) return false;
  Snap(&p);
  for (const Line& l : w.e) {
    const double e = double(l.A) * double(p.X) + double(l.B) * double(p.Y) + double(l.C);
    const double norm2 = double(l.A) * double(l.A) + double(l.B) * double(l.B);
    if (!(e >= 0.0 && e * e >= kMinInsidePx * kMinInsidePx * double(kSub * kSub) * norm2)) return false;
  }
  LightVertex(c, &p);
  *out = p;
  return true;
}

// The interior peak (shade::InteriorPeak) of the light whose highlight Gouraud misses most,
// if by more than the tolerance.
bool InteriorSplit(const Ctx& c, const Work& w, Vtx* out) {
  const Dir3 U[3] = {shade::ScaleD(w.v[0].n, c.sign), shade::ScaleD(w.v[1].n, c.sign),
                     shade::ScaleD(w.v[2].n, c.sign)};
  double best = kHighlightToleranceLevels, bestBeta[3] = {0, 0, 0};
  for (int l = 0; l < int(c.s->lights.size()); ++l) {
    const shade::FrameLight& light = c.s->lights[l];
    double beta[3];
    // The peak is N̂ = H, N̂·H = 1: a highlight only if the term can reach the tolerance.
    if (!(SpecularLevels(c, l, 1.0) > kHighlightToleranceLevels)) continue;
    if (!shade::InteriorPeak(U, shade::ToDir(light.H), beta)) continue;
    Dir3 n;
    Vec3 g{0, 0, 0};
    for (int i = 0; i < 3; ++i) {
      n = shade::AddD(n, shade::ScaleD(w.v[i].n, beta[i]));
      g = g + w.v[i].full * float(beta[i]);
    }
    const double err = ErrorLevels(Light(c, n, true), g);
    if (err > best) best = err, std::copy(beta, beta + 3, bestBeta);
  }
  return best > kHighlightToleranceLevels && InnerPoint(c, w, bestBeta, out);
}

// A piece is usable when it has setup's orientation and its region's corners stay within
// kMaxCornerShiftPx of its own vertices.
bool ValidPiece(const Work& p) {
  if (!(Area2(p.v[0], p.v[1], p.v[2]) > 0)) return false;
  for (int j = 0; j < 3; ++j) {
    double x, y;
    if (!Corner(p, j, &x, &y)) return false;
    const double dx = x - double(p.v[j].X) / kSub, dy = y - double(p.v[j].Y) / kSub;
    if (!(dx * dx + dy * dy <= kMaxCornerShiftPx * kMaxCornerShiftPx)) return false;
  }
  return true;
}

// The plane through three points (pixels) with values a, relative to origin (ox, oy):
// src/raster/setup.cc's ComputePlane, in double.
raster::Plane PlaneThrough(const double px[3], const double py[3], const double a[3], int ox, int oy) {
  const double dx1 = px[1] - px[0], dy1 = py[1] - py[0];
  const double dx2 = px[2] - px[0], dy2 = py[2] - py[0];
  const double invD = 1.0 / (dx1 * dy2 - dx2 * dy1);
  const double da1 = a[1] - a[0], da2 = a[2] - a[0];
  const double ax = (da1 * dy2 - da2 * dy1) * invD;
  const double ay = (da2 * dx1 - da1 * dx2) * invD;
  raster::Plane p;
  p.ax = float(ax);
  p.ay = float(ay);
  p.a0 = float(a[0] + ax * (ox + 0.5 - px[0]) + ay * (oy + 0.5 - py[0]));
  return p;
}

void Emit(Ctx& c, const Work& w, int depth) {
  if (c.record) {
    PieceVertices pv;
    for (int i = 0; i < 3; ++i) pv[i] = {w.v[i].X, w.v[i].Y};
    c.record->push_back(pv);
  }
  if (depth == 0) {  // not split: the triangle exactly as set up
    c.out->push_back(*c.parent);
    return;
  }
  TriangleSetup t = *c.parent;  // material, flags, origin, depth plane (and 1/w) stay
  for (int i = 0; i < 3; ++i) StoreEdge(w.e[i], i, &t.edges);
  // The colour planes through the region's corners (not the snapped vertices, which may
  // lie a little outside it), so every pixel of the piece is a mix of its three colours.
  double px[3], py[3];
  for (int j = 0; j < 3; ++j) Corner(w, j, &px[j], &py[j]);
  const double x0 = std::min({px[0], px[1], px[2]}), x1 = std::max({px[0], px[1], px[2]});
  const double y0 = std::min({py[0], py[1], py[2]}), y1 = std::max({py[0], py[1], py[2]});
  // Pixel centres inside [x0, x1] x [y0, y1], with a pixel to spare against rounding.
  t.minX = std::max(c.parent->minX, int32_t(std::floor(x0)) - 1);
  t.minY = std::max(c.parent->minY, int32_t(std::floor(y0)) - 1);
  t.maxX = std::min(c.parent->maxX, int32_t(std::ceil(x1)) + 1);
  t.maxY = std::min(c.parent->maxY, int32_t(std::ceil(y1)) + 1);
  if (t.minX >= t.maxX || t.minY >= t.maxY) return;  // inside no pixel row or column
  for (int k = 0; k < 3; ++k) {
    double a[3];
    for (int j = 0; j < 3; ++j) a[j] = double(w.v[j].color[k]) * (c.perspective ? w.v[j].q : 1.0);
    t.planes[k] = PlaneThrough(px, py, a, t.ox, t.oy);
  }
  c.out->push_back(t);
}

// Splits w where its edges or its inside miss a highlight (depth: w's level of splitting),
// and its pieces again. How deep is bounded by the split points' generations, a property
// of the edges (so that two triangles sharing an edge stop splitting it at the same
// point), and by kHighlightMaxPieces.
void Split(Ctx& c, const Work& w, int depth) {
  Vtx p[3];
  bool has[3];
  int count = 0;
  for (int i = 0; i < 3; ++i) count += has[i] = SplitEdge(c, w.v[(i + 1) % 3], w.v[(i + 2) % 3], &p[i]);
  Vtx x;
  const bool hasX = InteriorSplit(c, w, &x);
  Work sub[6];
  int ns = 0;
  if (hasX) {
    // A fan from x over the boundary v0 -> v1 -> v2 with its split points; the segment
    // from v[j] towards v[j+1] lies on line e[j+2].
    for (int j = 0; j < 3; ++j) {
      const int k = (j + 2) % 3;
      const Vtx* seg[3] = {&w.v[j], has[k] ? &p[k] : nullptr, &w.v[(j + 1) % 3]};
      for (int s = 0; s < 2; ++s) {
        if (!seg[s]) continue;
        const Vtx& a = *seg[s];
        const Vtx& b = seg[s + 1] ? *seg[s + 1] : *seg[s + 2];
        Work& q = sub[ns++];
        q.v[0] = x, q.v[1] = a, q.v[2] = b;
        q.e[0] = w.e[k], q.e[1] = MakeLine(b, x), q.e[2] = MakeLine(x, a);
      }
    }
  } else if (count >= 1) {
    // A split point p on edge i: the two pieces share the line from p to v[i]. The other
    // edges' split points come in the pieces' own splitting (each lies on an edge of one
    // piece, and an edge's split depends on its ends alone): a fan would need an inner
    // vertex, which a thin triangle may have no room for.
    const int i = has[0] ? 0 : (has[1] ? 1 : 2);
    const Vtx& o = w.v[i];
    Work& q0 = sub[ns++];
    q0.v[0] = o, q0.v[1] = w.v[(i + 1) % 3], q0.v[2] = p[i];
    q0.e[0] = w.e[i], q0.e[1] = MakeLine(p[i], o), q0.e[2] = w.e[(i + 2) % 3];
    Work& q1 = sub[ns++];
    q1.v[0] = o, q1.v[1] = p[i], q1.v[2] = w.v[(i + 2) % 3];
    q1.e[0] = w.e[i], q1.e[1] = w.e[(i + 1) % 3], q1.e[2] = MakeLine(o, p[i]);
  }
  bool ok = ns > 0 && c.pieces + ns - 1 <= kHighlightMaxPieces;
  for (int i = 0; ok && i < ns; ++i) ok = ValidPiece(sub[i]);
  if (ok) {
    c.pieces += ns - 1;
    for (int i = 0; i < ns; ++i) Split(c, sub[i], depth + 1);
    return;
  }
  Emit(c, w, depth);
}

// Splits the set-up triangle `tri` (of the screen vertices v) into c.out.
void SplitTriangle(Ctx& c, const raster::ScreenVertex v[3], const Vec3 normals[3], const TriangleSetup& tri,
                   int backOffset) {
  const bool back = tri.flags & raster::kBackFacing;
  const int first = back && backOffset >= 0 ? backOffset : 0;
  Vtx in[3];
  for (int i = 0; i < 3; ++i) {
    in[i].x = v[i].x, in[i].y = v[i].y, in[i].q = v[i].invW;
    in[i].n = shade::ToDir(normals[i]);
    in[i].color = {v[i].attr[first], v[i].attr[first + 1], v[i].attr[first + 2]};
    Snap(&in[i]);
  }
  c.parent = &tri;
  c.sign = back && backOffset >= 0 ? -1.0f : 1.0f;  // two-sided: a back face is lit flipped
  if (c.cut) {
    // Adaptive: a triangle on which no specular term can reach half a level has none that
    // reaches the tolerance either, so it is not split, and the analysis is left out.
    const size_t nl = c.s->lights.size();
    if (!shade::TriangleMayHaveHighlight(normals, c.sign, c.s->lights.data(), int(nl), c.cut)) {
      c.out->push_back(tri);
      return;
    }
    // The vertices' full-model colours, as frame setup would have them without adaptive.
    for (int i = 0; i < 3; ++i)
      in[i].full = shade::ShadeBlinnPhong(normals[i] * c.sign, *c.m, c.s->lights.data(), int(nl));
  } else {
    for (Vtx& x : in) x.full = x.color;
  }
  Work w;
  const bool swap = Area2(in[0], in[1], in[2]) < 0;  // setup's order
  w.v[0] = in[0], w.v[1] = in[swap ? 2 : 1], w.v[2] = in[swap ? 1 : 2];
  bool same = true;
  for (int i = 0; i < 3; ++i) {
    w.e[i] = MakeLine(w.v[(i + 1) % 3], w.v[(i + 2) % 3]);
    raster::EdgeSetup e;
    StoreEdge(w.e[i], i, &e);
    same = same && e.e00[i] == tri.edges.e00[i] && e.stepX[i] == tri.edges.stepX[i] &&
           e.stepY[i] == tri.edges.stepY[i];
  }
  if (!same) {  // cannot happen (the same arithmetic as setup); shade it unsplit then
    c.out->push_back(tri);
    return;
  }
  Split(c, w, 0);
}

}  // namespace

bool EmitHighlightTriangle(const raster::ScreenVertex v[3], const Vec3 normals[3], int width, int height,
                           const raster::SetupOptions& options, uint16_t material, const FrameShading& shading,
                           BinnedChunk* chunk, HighlightCounters* counters) {
  TriangleSetup tri;
  if (raster::SetupTriangle(v, width, height, options, &tri) != raster::SetupResult::kOk) return false;
  tri.material = material;
  tri.flatColor = 0;
  Ctx c;
  c.s = &shading;
  c.m = &shading.materials[material];
  c.cut = shading.adaptive ? shading.specularCutoff.data() + size_t(material) * shading.lights.size() : nullptr;
  c.perspective = options.perspectiveCorrect;
  c.out = &chunk->tris;
  const size_t before = chunk->tris.size();
  SplitTriangle(c, v, normals, tri, options.backOffset);
  const size_t made = chunk->tris.size() - before;
  if (c.pieces > 1) {
    counters->split += 1;
    counters->pieces += made;
  }
  return true;
}

void MarkAdaptive(const FrameShading& shading, const AdaptiveTriangle& t, uint16_t material, bool twoSided,
                  BinnedChunk* chunk, size_t first, HighlightCounters* counters, bool onePerTriangle) {
  int known[2] = {-1, -1};  // phong: the decision for the front and the back side, once made
  uint64_t full = 0;
  for (size_t i = first; i < chunk->tris.size(); ++i) {
    TriangleSetup& tri = chunk->tris[i];
    const int side = (tri.flags & raster::kBackFacing) && twoSided ? 1 : 0;
    bool keeps = true;
    switch (shading.model) {
      case ShadingModel::kFlat:
        keeps = t.faceFull[side];
        break;
      case ShadingModel::kGouraud:
        keeps = ((t.vertexFull[0] | t.vertexFull[1] | t.vertexFull[2]) >> side) & 1;
        break;
      case ShadingModel::kPhong:
        if (known[side] < 0) {
          const size_t nl = shading.lights.size();
          known[side] = shade::TriangleMayHaveHighlight(t.normal, side ? -1.0f : 1.0f, shading.lights.data(), int(nl),
                                                        shading.specularCutoff.data() + size_t(material) * nl);
        }
        keeps = known[side] != 0;
        break;
    }
    if (keeps) full += 1;
    else tri.flags |= raster::kNoHighlight;
  }
  counters->fullModel += onePerTriangle ? std::min<uint64_t>(full, 1) : full;
}

std::vector<TriangleSetup> HighlightPieces(const raster::ScreenVertex v[3], const Vec3 normals[3],
                                           const FrameShading& shading, int width, int height,
                                           std::vector<PieceVertices>* vertices) {
  SetupList out;
  raster::SetupOptions options;
  options.numPlanes = 3;
  TriangleSetup tri;
  if (raster::SetupTriangle(v, width, height, options, &tri) != raster::SetupResult::kOk) return {};
  Ctx c;
  c.s = &shading;
  c.m = &shading.materials[0];
  c.out = &out;
  c.record = vertices;
  SplitTriangle(c, v, normals, tri, -1);
  return std::vector<TriangleSetup>(out.begin(), out.end());
}

std::vector<uint32_t> HighlightCoverageCounts(const std::vector<raster::ScreenVertex>& verts,
                                              const std::vector<Vec3>& normals, const FrameShading& shading,
                                              int width, int height, HighlightCounters* counters) {
  raster::SetupOptions options;
  options.numPlanes = 3;
  const TileGrid grid{(width + kTileSize - 1) / kTileSize, (height + kTileSize - 1) / kTileSize};
  BinnedChunk chunk;
  for (size_t t = 0; t + 2 < verts.size(); t += 3)
    EmitHighlightTriangle(&verts[t], &normals[t], width, height, options, 0, shading, &chunk, counters);
  BinTriangles(grid, &chunk);
  FrameShading counting = shading;
  counting.coverageCount = true;
  std::vector<uint32_t> counts(size_t(width) * height);
  const TileContext ctx{&counting, &chunk, 1, grid, FrameOutput{width, height, nullptr, counts.data()}};
  auto buffer = std::make_unique<TileBuffer>();
  for (int tile = 0; tile < grid.Count(); ++tile) ShadeTile(ctx, tile, buffer.get());
  return counts;
}

}  // namespace fastshade::render
