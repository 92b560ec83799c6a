#include "shade/highlight_split.h"

#include <algorithm>
#include <cmath>

#include "raster/edge.h"
#include "shade/highlight.h"

namespace fastshade::shade {
namespace {

using raster::EdgeLine;
using raster::TriangleSetup;

constexpr int64_t kSub = raster::kSubpixel;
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
struct SplitVertex {
  float x = 0, y = 0;    // screen position, pixels
  int64_t X = 0, Y = 0;  // snapped as SetupTriangle snaps: 1/256 pixel
  double q = 1;          // 1/w, affine in screen space
  Dir3 n;                // the normal as Phong interpolates it there (not unit)
  Vec3 color;            // the lit intensity of the side shaded
  // The same by the full model: what the decisions to split compare, so that adaptive
  // shading (whose colours differ by less than half a level) never splits differently.
  Vec3 full;
  int generation = 0;  // 0: a vertex of the input triangle; a split point: its edge's + 1

  void Snap() {
    X = raster::SnapToSubpixel(x);
    Y = raster::SnapToSubpixel(y);
  }
};

EdgeLine LineThrough(const SplitVertex& a, const SplitVertex& b) { return EdgeLine::Through(a.X, a.Y, b.X, b.Y); }

int64_t DoubleArea(const SplitVertex& a, const SplitVertex& b, const SplitVertex& c) {
  return raster::DoubleArea(a.X, a.Y, b.X, b.Y, c.X, c.Y);
}

// A triangle to shade or split: its vertices in setup's order (DoubleArea > 0) and the
// lines of its region, e[i] running from v[i+1] to v[i+2]. A piece's region is the
// intersection of its three lines, which are its parent's where it lies on the parent's
// boundary.
struct Piece {
  SplitVertex v[3];
  EdgeLine e[3];
};

// Where lines e[j+1] and e[j+2] meet: corner j of the region, in pixels.
bool Corner(const Piece& w, int j, double* x, double* y) {
  const raster::LineIntersection p = raster::Intersect(w.e[(j + 1) % 3], w.e[(j + 2) % 3]);
  if (p.det == 0) return false;
  *x = double(p.nx) / double(p.det) / double(kSub);
  *y = double(p.ny) / double(p.det) / double(kSub);
  return true;
}

// A piece is usable when it has setup's orientation and its region's corners stay within
// kMaxCornerShiftPx of its own vertices.
bool ValidPiece(const Piece& p) {
  if (!(DoubleArea(p.v[0], p.v[1], p.v[2]) > 0)) return false;
  for (int j = 0; j < 3; ++j) {
    double x, y;
    if (!Corner(p, j, &x, &y)) return false;
    const double dx = x - double(p.v[j].X) / kSub, dy = y - double(p.v[j].Y) / kSub;
    if (!(dx * dx + dy * dy <= kMaxCornerShiftPx * kMaxCornerShiftPx)) return false;
  }
  return true;
}

Vec3 LerpColor(Vec3 a, Vec3 b, double t) {
  return {float(a.x + t * (b.x - a.x)), float(a.y + t * (b.y - a.y)), float(a.z + t * (b.z - a.z))};
}

double ErrorLevels(Vec3 exact, Vec3 interpolated) {
  return 255.0 * std::max({std::abs(double(exact.x) - interpolated.x), std::abs(double(exact.y) - interpolated.y),
                           std::abs(double(exact.z) - interpolated.z)});
}

// The split of one set-up triangle into pieces appended to `out`.
class HighlightSplitter {
 public:
  // cutoffs: the material's adaptive cutoffs (FrameShading::CutoffsOf), or null.
  HighlightSplitter(const FrameShading& shading, uint16_t material, const float* cutoffs, bool perspective,
                    raster::SetupList* out, std::vector<PieceVertices>* record)
      : shading_(shading),
        material_(shading.materials[material]),
        cutoffs_(cutoffs),
        perspective_(perspective),
        out_(out),
        record_(record) {}

  // Splits the set-up triangle `tri` (of the screen vertices v) into out.
  void SplitTriangle(const raster::ScreenVertex v[3], const Vec3 normals[3], const TriangleSetup& tri, int backOffset);
  // Pieces the triangle has (1: not split).
  int pieces() const { return pieces_; }

 private:
  // The lighting of normal n (not unit) with the frame's adaptive cutoffs, or the full model.
  Vec3 Light(Dir3 n, bool full = false) const {
    const double l = NormD(n);
    const Vec3 u = l > 0.0 ? Vec3{float(n.x / l), float(n.y / l), float(n.z / l)} : Vec3{};
    return ShadeBlinnPhong(u * sign_, material_, shading_.lights.data(), int(shading_.lights.size()),
                           full ? nullptr : cutoffs_);
  }
  void LightVertex(SplitVertex* v) const {
    v->full = Light(v->n, true);
    v->color = cutoffs_ ? Light(v->n) : v->full;
  }
  // Light l's specular term in levels (max over the channels) at N̂·H = t.
  double SpecularLevels(int l, double t) const {
    const Vec3 col = shading_.lights[l].color, ks = material_.ks;
    const double k = 255.0 * std::max({double(col.x) * ks.x, double(col.y) * ks.y, double(col.z) * ks.z});
    return k * double(SpecularTerm(material_, float(std::max(0.0, t))));
  }
  // Screen parameter of normal parameter u on the edge a -> b: the same with affine
  // interpolation; with perspective the normal (and Gouraud's colour) is linear in the 3D
  // parameter, s = u·q_a / ((1 − u)·q_b + u·q_a).
  double ScreenParam(const SplitVertex& a, const SplitVertex& b, double u) const {
    return perspective_ ? u * a.q / ((1.0 - u) * b.q + u * a.q) : u;
  }
  SplitVertex PointOnEdge(const SplitVertex& a, const SplitVertex& b, double u, double s) const;
  bool EdgeSplitOrdered(const SplitVertex& a, const SplitVertex& b, SplitVertex* out) const;
  bool SplitEdge(const SplitVertex& a, const SplitVertex& b, SplitVertex* out) const {
    const bool ordered = a.x < b.x || (a.x == b.x && a.y <= b.y);
    return ordered ? EdgeSplitOrdered(a, b, out) : EdgeSplitOrdered(b, a, out);
  }
  bool InnerPoint(const Piece& w, const double beta[3], SplitVertex* out) const;
  bool InteriorSplit(const Piece& w, SplitVertex* out) const;
  void Emit(const Piece& w, int depth);
  void Split(const Piece& w, int depth);

  const FrameShading& shading_;
  const FrameMaterial& material_;
  const float* cutoffs_;  // adaptive cutoffs of the material, or null
  bool perspective_;
  raster::SetupList* out_;
  std::vector<PieceVertices>* record_;
  float sign_ = 1;  // -1: a back face, lit with the flipped normal
  const TriangleSetup* parent_ = nullptr;
  int pieces_ = 1;  // pieces the triangle has if splitting stopped now
};

SplitVertex HighlightSplitter::PointOnEdge(const SplitVertex& a, const SplitVertex& b, double u, double s) const {
  SplitVertex p;
  p.x = float(double(a.x) + s * (double(b.x) - double(a.x)));
  p.y = float(double(a.y) + s * (double(b.y) - double(a.y)));
  p.q = a.q + s * (b.q - a.q);
  p.n = shade::Lerp(a.n, b.n, u);
  LightVertex(&p);
  p.generation = std::max(a.generation, b.generation) + 1;
  p.Snap();
  return p;
}

// Whether and where to split the edge a -> b. A function of (a, b) alone, and the callers
// pass the two ends in a fixed order (SplitEdge), so the two triangles that share the
// edge decide the same. Candidates: each light's §4 peak inside the edge, preferred, and
// the midpoint (the shape of the highlight once its peak is a vertex); a split needs the
// error there above the tolerance and some light's specular term able to reach it.
bool HighlightSplitter::EdgeSplitOrdered(const SplitVertex& a, const SplitVertex& b, SplitVertex* out) const {
  if (std::max(a.generation, b.generation) >= kHighlightMaxDepth) return false;
  const double dx = double(b.x) - a.x, dy = double(b.y) - a.y;
  const double len = std::sqrt(dx * dx + dy * dy);  // not std::hypot: slow, and nothing overflows here
  if (!(len >= 2.0 * kMinEdgeOffsetPx)) return false;
  const int nl = int(shading_.lights.size());
  const Dir3 na = ScaleD(a.n, sign_), nb = ScaleD(b.n, sign_);
  // The peaks of up to kStored lights stay on the stack; more lights are analysed again in
  // the second loop instead of stored.
  constexpr int kStored = 8;
  EdgePeak peaks[kStored];
  double reach = 0;
  for (int l = 0; l < nl; ++l) {
    const EdgePeak p = MaxAlongEdge(na, nb, ToDir(shading_.lights[l].H));
    if (l < kStored) peaks[l] = p;
    reach += SpecularLevels(l, p.value);
  }
  if (!(reach > kHighlightToleranceLevels)) return false;  // no highlight on this edge
  double bestPeakErr = kHighlightToleranceLevels, bestPeakU = -1;
  for (int l = 0; l < nl; ++l) {
    const EdgePeak p = l < kStored ? peaks[l] : MaxAlongEdge(na, nb, ToDir(shading_.lights[l].H));
    if (!p.interior) continue;
    const double s = ScreenParam(a, b, p.u);
    if (!(s * len >= kMinEdgeOffsetPx && (1.0 - s) * len >= kMinEdgeOffsetPx)) continue;
    const double err = ErrorLevels(Light(shade::Lerp(a.n, b.n, p.u), true), LerpColor(a.full, b.full, p.u));
    if (err > bestPeakErr) bestPeakErr = err, bestPeakU = p.u;
  }
  if (bestPeakU >= 0.0) {
    *out = PointOnEdge(a, b, bestPeakU, ScreenParam(a, b, bestPeakU));
    return true;
  }
  const double s = 0.5;
  const double u = perspective_ ? s * b.q / ((1.0 - s) * a.q + s * b.q) : s;
  const SplitVertex mid = PointOnEdge(a, b, u, s);
  if (!(ErrorLevels(mid.full, LerpColor(a.full, b.full, u)) > kHighlightToleranceLevels)) return false;
  *out = mid;
  return true;
}

// The point of barycentric β (in the normal's parameter) of w, if it lies at least
// kMinInsidePx inside every line of w.
bool HighlightSplitter::InnerPoint(const Piece& w, const double beta[3], SplitVertex* out) const {
  double sigma[3];  // screen barycentrics: β, or β_i / q_i normalized with perspective
  double sum = 0;
  for (int i = 0; i < 3; ++i) sum += sigma[i] = perspective_ ? beta[i] / w.v[i].q : beta[i];
  if (!(sum > 0.0)) return false;
  SplitVertex p;
  double x = 0, y = 0;
  p.q = 0;
  for (int i = 0; i < 3; ++i) {
    const double si = sigma[i] / sum;
    x += si * w.v[i].x, y += si * w.v[i].y, p.q += si * w.v[i].q;
    p.n = AddD(p.n, ScaleD(w.v[i].n, beta[i]));
  }
  p.x = float(x), p.y = float(y);
  p.generation = std::max({w.v[0].generation, w.v[1].generation, w.v[2].generation}) + 1;
  if (p.generation > kHighlightMaxDepth) return false;
  p.Snap();
  for (const EdgeLine& l : w.e) {
    const double e = double(l.A) * double(p.X) + double(l.B) * double(p.Y) + double(l.C);
    const double norm2 = double(l.A) * double(l.A) + double(l.B) * double(l.B);
    if (!(e >= 0.0 && e * e >= kMinInsidePx * kMinInsidePx * double(kSub * kSub) * norm2)) return false;
  }
  LightVertex(&p);
  *out = p;
  return true;
}

// The interior peak (InteriorPeak) of the light whose highlight Gouraud misses most, if by
// more than the tolerance.
bool HighlightSplitter::InteriorSplit(const Piece& w, SplitVertex* out) const {
  const Dir3 U[3] = {ScaleD(w.v[0].n, sign_), ScaleD(w.v[1].n, sign_), ScaleD(w.v[2].n, sign_)};
  double best = kHighlightToleranceLevels, bestBeta[3] = {0, 0, 0};
  for (int l = 0; l < int(shading_.lights.size()); ++l) {
    const FrameLight& light = shading_.lights[l];
    double beta[3];
    // The peak is N̂ = H, N̂·H = 1: a highlight only if the term can reach the tolerance.
    if (!(SpecularLevels(l, 1.0) > kHighlightToleranceLevels)) continue;
    if (!InteriorPeak(U, ToDir(light.H), beta)) continue;
    Dir3 n;
    Vec3 g{0, 0, 0};
    for (int i = 0; i < 3; ++i) {
      n = AddD(n, ScaleD(w.v[i].n, beta[i]));
      g = g + w.v[i].full * float(beta[i]);
    }
    const double err = ErrorLevels(Light(n, true), g);
    if (err > best) best = err, std::copy(beta, beta + 3, bestBeta);
  }
  return best > kHighlightToleranceLevels && InnerPoint(w, bestBeta, out);
}

void HighlightSplitter::Emit(const Piece& w, int depth) {
  if (record_) {
    PieceVertices pv;
    for (int i = 0; i < 3; ++i) pv[i] = {w.v[i].X, w.v[i].Y};
    record_->push_back(pv);
  }
  if (depth == 0) {  // not split: the triangle exactly as set up
    out_->push_back(*parent_);
    return;
  }
  TriangleSetup t = *parent_;  // material, flags, origin, depth plane (and 1/w) stay
  for (int i = 0; i < 3; ++i) raster::StoreEdge(w.e[i], raster::TieRule::kTopLeft, i, &t.edges);
  // The colour planes through the region's corners (not the snapped vertices, which may
  // lie a little outside it), so every pixel of the piece is a mix of its three colours.
  double px[3], py[3];
  for (int j = 0; j < 3; ++j) Corner(w, j, &px[j], &py[j]);
  const double x0 = std::min({px[0], px[1], px[2]}), x1 = std::max({px[0], px[1], px[2]});
  const double y0 = std::min({py[0], py[1], py[2]}), y1 = std::max({py[0], py[1], py[2]});
  // Pixel centres inside [x0, x1] x [y0, y1], with a pixel to spare against rounding.
  t.minX = std::max(parent_->minX, int32_t(std::floor(x0)) - 1);
  t.minY = std::max(parent_->minY, int32_t(std::floor(y0)) - 1);
  t.maxX = std::min(parent_->maxX, int32_t(std::ceil(x1)) + 1);
  t.maxY = std::min(parent_->maxY, int32_t(std::ceil(y1)) + 1);
  if (t.minX >= t.maxX || t.minY >= t.maxY) return;  // inside no pixel row or column
  const double invD = raster::InverseDoubleArea(px, py);
  for (int k = 0; k < 3; ++k) {
    double a[3];
    for (int j = 0; j < 3; ++j) a[j] = double(w.v[j].color[k]) * (perspective_ ? w.v[j].q : 1.0);
    t.planes[k] = raster::PlaneThrough(px, py, invD, a, t.ox, t.oy);
  }
  out_->push_back(t);
}

// Splits w where its edges or its inside miss a highlight (depth: w's level of splitting),
// and its pieces again. How deep is bounded by the split points' generations, a property
// of the edges (so that two triangles sharing an edge stop splitting it at the same
// point), and by kHighlightMaxPieces.
void HighlightSplitter::Split(const Piece& w, int depth) {
  SplitVertex p[3];
  bool has[3];
  int count = 0;
  for (int i = 0; i < 3; ++i) count += has[i] = SplitEdge(w.v[(i + 1) % 3], w.v[(i + 2) % 3], &p[i]);
  SplitVertex x;
  const bool hasX = InteriorSplit(w, &x);
  Piece sub[6];
  int ns = 0;
  if (hasX) {
    // A fan from x over the boundary v0 -> v1 -> v2 with its split points; the segment
    // from v[j] towards v[j+1] lies on line e[j+2].
    for (int j = 0; j < 3; ++j) {
      const int k = (j + 2) % 3;
      const SplitVertex* seg[3] = {&w.v[j], has[k] ? &p[k] : nullptr, &w.v[(j + 1) % 3]};
      for (int s = 0; s < 2; ++s) {
        if (!seg[s]) continue;
        const SplitVertex& a = *seg[s];
        const SplitVertex& b = seg[s + 1] ? *seg[s + 1] : *seg[s + 2];
        Piece& q = sub[ns++];
        q.v[0] = x, q.v[1] = a, q.v[2] = b;
        q.e[0] = w.e[k], q.e[1] = LineThrough(b, x), q.e[2] = LineThrough(x, a);
      }
    }
  } else if (count >= 1) {
    // A split point p on edge i: the two pieces share the line from p to v[i]. The other
    // edges' split points come in the pieces' own splitting (each lies on an edge of one
    // piece, and an edge's split depends on its ends alone): a fan would need an inner
    // vertex, which a thin triangle may have no room for.
    const int i = has[0] ? 0 : (has[1] ? 1 : 2);
    const SplitVertex& o = w.v[i];
    Piece& q0 = sub[ns++];
    q0.v[0] = o, q0.v[1] = w.v[(i + 1) % 3], q0.v[2] = p[i];
    q0.e[0] = w.e[i], q0.e[1] = LineThrough(p[i], o), q0.e[2] = w.e[(i + 2) % 3];
    Piece& q1 = sub[ns++];
    q1.v[0] = o, q1.v[1] = p[i], q1.v[2] = w.v[(i + 2) % 3];
    q1.e[0] = w.e[i], q1.e[1] = w.e[(i + 1) % 3], q1.e[2] = LineThrough(o, p[i]);
  }
  bool ok = ns > 0 && pieces_ + ns - 1 <= kHighlightMaxPieces;
  for (int i = 0; ok && i < ns; ++i) ok = ValidPiece(sub[i]);
  if (ok) {
    pieces_ += ns - 1;
    for (int i = 0; i < ns; ++i) Split(sub[i], depth + 1);
    return;
  }
  Emit(w, depth);
}

void HighlightSplitter::SplitTriangle(const raster::ScreenVertex v[3], const Vec3 normals[3], const TriangleSetup& tri,
                                      int backOffset) {
  const bool back = tri.flags & raster::kBackFacing;
  const int first = back && backOffset >= 0 ? backOffset : 0;
  SplitVertex in[3];
  for (int i = 0; i < 3; ++i) {
    in[i].x = v[i].x, in[i].y = v[i].y, in[i].q = v[i].invW;
    in[i].n = ToDir(normals[i]);
    in[i].color = {v[i].attr[first], v[i].attr[first + 1], v[i].attr[first + 2]};
    in[i].Snap();
  }
  parent_ = &tri;
  sign_ = back && backOffset >= 0 ? -1.0f : 1.0f;  // two-sided: a back face is lit flipped
  if (cutoffs_) {
    // Adaptive: a triangle on which no specular term can reach half a level has none that
    // reaches the tolerance either, so it is not split, and the analysis is left out.
    const int nl = int(shading_.lights.size());
    if (!TriangleMayHaveHighlight(normals, sign_, shading_.lights.data(), nl, cutoffs_)) {
      out_->push_back(tri);
      return;
    }
    // The vertices' full-model colours, as the triangle stage would have them without adaptive.
    for (int i = 0; i < 3; ++i) in[i].full = ShadeBlinnPhong(normals[i] * sign_, material_, shading_.lights.data(), nl);
  } else {
    for (SplitVertex& x : in) x.full = x.color;
  }
  Piece w;
  const bool swap = DoubleArea(in[0], in[1], in[2]) < 0;  // setup's order
  w.v[0] = in[0], w.v[1] = in[swap ? 2 : 1], w.v[2] = in[swap ? 1 : 2];
  bool same = true;
  for (int i = 0; i < 3; ++i) {
    w.e[i] = LineThrough(w.v[(i + 1) % 3], w.v[(i + 2) % 3]);
    raster::EdgeSetup e;
    raster::StoreEdge(w.e[i], raster::TieRule::kTopLeft, i, &e);
    same = same && e.e00[i] == tri.edges.e00[i] && e.stepX[i] == tri.edges.stepX[i] && e.stepY[i] == tri.edges.stepY[i];
  }
  if (!same) {  // cannot happen (the same arithmetic as setup); shade it unsplit then
    out_->push_back(tri);
    return;
  }
  Split(w, 0);
}

}  // namespace

bool EmitHighlightTriangle(const raster::ScreenVertex v[3], const Vec3 normals[3], int width, int height,
                           const raster::SetupOptions& options, uint16_t material, const FrameShading& shading,
                           raster::SetupList* out, HighlightCounters* counters) {
  TriangleSetup tri;
  if (raster::SetupTriangle(v, width, height, options, &tri) != raster::SetupResult::kOk) return false;
  tri.material = material;
  tri.flatColor = 0;
  HighlightSplitter splitter(shading, material, shading.CutoffsOf(material), options.perspectiveCorrect, out, nullptr);
  const size_t before = out->size();
  splitter.SplitTriangle(v, normals, tri, options.backOffset);
  if (splitter.pieces() > 1) {
    counters->split += 1;
    counters->pieces += out->size() - before;
  }
  return true;
}

std::vector<TriangleSetup> HighlightPieces(const raster::ScreenVertex v[3], const Vec3 normals[3],
                                           const FrameShading& shading, int width, int height,
                                           std::vector<PieceVertices>* vertices) {
  raster::SetupList out;
  raster::SetupOptions options;
  options.numPlanes = 3;
  TriangleSetup tri;
  if (raster::SetupTriangle(v, width, height, options, &tri) != raster::SetupResult::kOk) return {};
  HighlightSplitter splitter(shading, 0, nullptr, false, &out, vertices);
  splitter.SplitTriangle(v, normals, tri, -1);
  return std::vector<TriangleSetup>(out.begin(), out.end());
}

}  // namespace fastshade::shade
