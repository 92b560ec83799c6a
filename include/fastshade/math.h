// Small vector and matrix types of the public API. Column vectors, column-major
// matrices (OpenGL's convention): clip = clipFromView * viewFromWorld * p.
#pragma once

#include <cmath>

namespace fastshade {

struct Vec3 {
  float x = 0, y = 0, z = 0;
  constexpr Vec3() = default;
  constexpr Vec3(float x_, float y_, float z_) : x(x_), y(y_), z(z_) {}
  constexpr float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
};

struct Vec4 {
  float x = 0, y = 0, z = 0, w = 0;
  constexpr Vec4() = default;
  constexpr Vec4(float x_, float y_, float z_, float w_) : x(x_), y(y_), z(z_), w(w_) {}
};

constexpr Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
constexpr Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
constexpr Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
constexpr Vec3 operator*(Vec3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
constexpr Vec3 operator*(float s, Vec3 a) { return a * s; }
constexpr Vec3 Mul(Vec3 a, Vec3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
constexpr float Dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 Cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float Length(Vec3 a) { return std::sqrt(Dot(a, a)); }
// Returns the zero vector for a zero (or non-finite) input instead of NaN.
inline Vec3 Normalize(Vec3 a) {
  const float len = Length(a);
  return (len > 0.0f && std::isfinite(len)) ? a * (1.0f / len) : Vec3{};
}

// 4x4 matrix, column-major: m[col][row].
struct Mat4 {
  float m[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};

  static Mat4 Identity() { return {}; }
  static Mat4 Translate(Vec3 t);
  static Mat4 Scale(Vec3 s);
  static Mat4 RotateX(float degrees);
  static Mat4 RotateY(float degrees);
  static Mat4 RotateZ(float degrees);
  // Right-handed view matrix looking from eye to target (gluLookAt).
  static Mat4 LookAt(Vec3 eye, Vec3 target, Vec3 up);
  // OpenGL perspective projection (gluPerspective): depth maps to [-1, 1] in NDC.
  static Mat4 Perspective(float fovYDegrees, float aspect, float near, float far);
  // OpenGL orthographic projection (glOrtho) of the box [-halfWidth, halfWidth] x
  // [-halfHeight, halfHeight] x [-far, -near] in view space: depth maps to [-1, 1], w = 1.
  static Mat4 Orthographic(float halfWidth, float halfHeight, float near, float far);

  float operator()(int row, int col) const { return m[col][row]; }
  float& operator()(int row, int col) { return m[col][row]; }
  // Determinant of the upper-left 3x3 (the linear part), in double: below zero the matrix
  // mirrors, turning counter-clockwise triangles clockwise.
  double Determinant3() const;

  Vec4 operator*(Vec4 v) const {
    return {m[0][0] * v.x + m[1][0] * v.y + m[2][0] * v.z + m[3][0] * v.w,
            m[0][1] * v.x + m[1][1] * v.y + m[2][1] * v.z + m[3][1] * v.w,
            m[0][2] * v.x + m[1][2] * v.y + m[2][2] * v.z + m[3][2] * v.w,
            m[0][3] * v.x + m[1][3] * v.y + m[2][3] * v.z + m[3][3] * v.w};
  }
  Vec3 TransformPoint(Vec3 p) const {  // w = 1, no divide
    const Vec4 r = (*this) * Vec4{p.x, p.y, p.z, 1.0f};
    return {r.x, r.y, r.z};
  }
  Vec3 TransformVector(Vec3 v) const {  // w = 0
    const Vec4 r = (*this) * Vec4{v.x, v.y, v.z, 0.0f};
    return {r.x, r.y, r.z};
  }
  Mat4 Inverse() const;                // general 4x4 inverse (cofactors)
  Mat4 Transpose() const;
};

Mat4 operator*(const Mat4& a, const Mat4& b);

}  // namespace fastshade
