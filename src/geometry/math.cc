#include "fastshade/math.h"

#include <numbers>

namespace fastshade {
namespace {
float Radians(float degrees) { return degrees * (std::numbers::pi_v<float> / 180.0f); }
}  // namespace

Mat4 Mat4::Translate(Vec3 t) {
  Mat4 r;
  r(0, 3) = t.x;
  r(1, 3) = t.y;
  r(2, 3) = t.z;
  return r;
}

Mat4 Mat4::Scale(Vec3 s) {
  Mat4 r;
  r(0, 0) = s.x;
  r(1, 1) = s.y;
  r(2, 2) = s.z;
  return r;
}

Mat4 Mat4::RotateX(float degrees) {
  const float c = std::cos(Radians(degrees)), s = std::sin(Radians(degrees));
  Mat4 r;
  r(1, 1) = c;
  r(1, 2) = -s;
  r(2, 1) = s;
  r(2, 2) = c;
  return r;
}

Mat4 Mat4::RotateY(float degrees) {
  const float c = std::cos(Radians(degrees)), s = std::sin(Radians(degrees));
  Mat4 r;
  r(0, 0) = c;
  r(0, 2) = s;
  r(2, 0) = -s;
  r(2, 2) = c;
  return r;
}

Mat4 Mat4::RotateZ(float degrees) {
  const float c = std::cos(Radians(degrees)), s = std::sin(Radians(degrees));
  Mat4 r;
  r(0, 0) = c;
  r(0, 1) = -s;
  r(1, 0) = s;
  r(1, 1) = c;
  return r;
}

Mat4 Mat4::LookAt(Vec3 eye, Vec3 target, Vec3 up) {
  const Vec3 f = Normalize(target - eye);
  Vec3 s = Normalize(Cross(f, up));
  if (Dot(s, s) == 0.0f) {
    // up parallel to the view direction: pick any perpendicular axis.
    s = Normalize(Cross(f, std::abs(f.y) < 0.9f ? Vec3{0, 1, 0} : Vec3{1, 0, 0}));
  }
  const Vec3 u = Cross(s, f);
  Mat4 r;
  r(0, 0) = s.x, r(0, 1) = s.y, r(0, 2) = s.z, r(0, 3) = -Dot(s, eye);
  r(1, 0) = u.x, r(1, 1) = u.y, r(1, 2) = u.z, r(1, 3) = -Dot(u, eye);
  r(2, 0) = -f.x, r(2, 1) = -f.y, r(2, 2) = -f.z, r(2, 3) = Dot(f, eye);
  return r;
}

Mat4 Mat4::Perspective(float fovYDegrees, float aspect, float near, float far) {
  const float f = 1.0f / std::tan(Radians(fovYDegrees) * 0.5f);
  Mat4 r;
  r(0, 0) = f / aspect;
  r(1, 1) = f;
  r(2, 2) = (far + near) / (near - far);
  r(2, 3) = 2.0f * far * near / (near - far);
  r(3, 2) = -1.0f;
  r(3, 3) = 0.0f;
  return r;
}

Mat4 Mat4::Orthographic(float halfWidth, float halfHeight, float near, float far) {
  Mat4 r = Identity();
  r(0, 0) = 1.0f / halfWidth;
  r(1, 1) = 1.0f / halfHeight;
  r(2, 2) = 2.0f / (near - far);
  r(2, 3) = (far + near) / (near - far);
  return r;
}

double Mat4::Determinant3() const {
  const Mat4& w = *this;
  return double(w(0, 0)) * (double(w(1, 1)) * w(2, 2) - double(w(1, 2)) * w(2, 1)) -
         double(w(0, 1)) * (double(w(1, 0)) * w(2, 2) - double(w(1, 2)) * w(2, 0)) +
         double(w(0, 2)) * (double(w(1, 0)) * w(2, 1) - double(w(1, 1)) * w(2, 0));
}

Mat4 Mat4::Transpose() const {
  Mat4 r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r(i, j) = (*this)(j, i);
  return r;
}

Mat4 Mat4::Inverse() const {
  // Cofactor expansion in double: the matrices here are small affine or projective ones,
  // and double keeps the inverse-transpose of a scaled model matrix accurate.
  double a[16], inv[16];
  for (int i = 0; i < 16; ++i) a[i] = m[i / 4][i % 4];  // a[col*4+row]
  inv[0] = a[5] * a[10] * a[15] - a[5] * a[11] * a[14] - a[9] * a[6] * a[15] +
           a[9] * a[7] * a[14] + a[13] * a[6] * a[11] - a[13] * a[7] * a[10];
  inv[4] = -a[4] * a[10] * a[15] + a[4] * a[11] * a[14] + a[8] * a[6] * a[15] -
           a[8] * a[7] * a[14] - a[12] * a[6] * a[11] + a[12] * a[7] * a[10];
  inv[8] = a[4] * a[9] * a[15] - a[4] * a[11] * a[13] - a[8] * a[5] * a[15] +
           a[8] * a[7] * a[13] + a[12] * a[5] * a[11] - a[12] * a[7] * a[9];
  inv[12] = -a[4] * a[9] * a[14] + a[4] * a[10] * a[13] + a[8] * a[5] * a[14] -
            a[8] * a[6] * a[13] - a[12] * a[5] * a[10] + a[12] * a[6] * a[9];
  inv[1] = -a[1] * a[10] * a[15] + a[1] * a[11] * a[14] + a[9] * a[2] * a[15] -
           a[9] * a[3] * a[14] - a[13] * a[2] * a[11] + a[13] * a[3] * a[10];
  inv[5] = a[0] * a[10] * a[15] - a[0] * a[11] * a[14] - a[8] * a[2] * a[15] +
           a[8] * a[3] * a[14] + a[12] * a[2] * a[11] - a[12] * a[3] * a[10];
  inv[9] = -a[0] * a[9] * a[15] + a[0] * a[11] * a[13] + a[8] * a[1] * a[15] -
           a[8] * a[3] * a[13] - a[12] * a[1] * a[11] + a[12] * a[3] * a[9];
  inv[13] = a[0] * a[9] * a[14] - a[0] * a[10] * a[13] - a[8] * a[1] * a[14] +
            a[8] * a[2] * a[13] + a[12] * a[1] * a[10] - a[12] * a[2] * a[9];
  inv[2] = a[1] * a[6] * a[15] - a[1] * a[7] * a[14] - a[5] * a[2] * a[15] +
           a[5] * a[3] * a[14] + a[13] * a[2] * a[7] - a[13] * a[3] * a[6];
  inv[6] = -a[0] * a[6] * a[15] + a[0] * a[7] * a[14] + a[4] * a[2] * a[15] -
           a[4] * a[3] * a[14] - a[12] * a[2] * a[7] + a[12] * a[3] * a[6];
  inv[10] = a[0] * a[5] * a[15] - a[0] * a[7] * a[13] - a[4] * a[1] * a[15] +
            a[4] * a[3] * a[13] + a[12] * a[1] * a[7] - a[12] * a[3] * a[5];
  inv[14] = -a[0] * a[5] * a[14] + a[0] * a[6] * a[13] + a[4] * a[1] * a[14] -
            a[4] * a[2] * a[13] - a[12] * a[1] * a[6] + a[12] * a[2] * a[5];
  inv[3] = -a[1] * a[6] * a[11] + a[1] * a[7] * a[10] + a[5] * a[2] * a[11] -
           a[5] * a[3] * a[10] - a[9] * a[2] * a[7] + a[9] * a[3] * a[6];
  inv[7] = a[0] * a[6] * a[11] - a[0] * a[7] * a[10] - a[4] * a[2] * a[11] +
           a[4] * a[3] * a[10] + a[8] * a[2] * a[7] - a[8] * a[3] * a[6];
  inv[11] = -a[0] * a[5] * a[11] + a[0] * a[7] * a[9] + a[4] * a[1] * a[11] -
            a[4] * a[3] * a[9] - a[8] * a[1] * a[7] + a[8] * a[3] * a[5];
  inv[15] = a[0] * a[5] * a[10] - a[0] * a[6] * a[9] - a[4] * a[1] * a[10] +
            a[4] * a[2] * a[9] + a[8] * a[1] * a[6] - a[8] * a[2] * a[5];
  const double det = a[0] * inv[0] + a[1] * inv[4] + a[2] * inv[8] + a[3] * inv[12];
  Mat4 r;
  if (det == 0.0) {
    for (auto& col : r.m)
      for (float& v : col) v = 0.0f;
    return r;
  }
  for (int i = 0; i < 16; ++i) r.m[i / 4][i % 4] = float(inv[i] / det);
  return r;
}

Mat4 operator*(const Mat4& a, const Mat4& b) {
  Mat4 r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      float s = 0;
      for (int k = 0; k < 4; ++k) s += a(i, k) * b(k, j);
      r(i, j) = s;
    }
  return r;
}

}  // namespace fastshade
