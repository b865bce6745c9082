// tms/core/vec3.hpp: the 3-vector used inside kernels (double precision, trivially copyable, usable
// on the device). Eigen stays on the host side (analysis); kernels use this.
#pragma once

#include <cmath>

#include "tms/config.hpp"

namespace tms {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;

  TMS_HD TMS_INLINE constexpr Vec3& operator+=(const Vec3& o) {
    x += o.x; y += o.y; z += o.z;
    return *this;
  }
  TMS_HD TMS_INLINE constexpr Vec3& operator-=(const Vec3& o) {
    x -= o.x; y -= o.y; z -= o.z;
    return *this;
  }
  TMS_HD TMS_INLINE constexpr Vec3& operator*=(double s) {
    x *= s; y *= s; z *= s;
    return *this;
  }
};

TMS_HD TMS_INLINE constexpr Vec3 operator+(Vec3 a, const Vec3& b) { return a += b; }
TMS_HD TMS_INLINE constexpr Vec3 operator-(Vec3 a, const Vec3& b) { return a -= b; }
TMS_HD TMS_INLINE constexpr Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
TMS_HD TMS_INLINE constexpr Vec3 operator*(double s, Vec3 a) { return a *= s; }
TMS_HD TMS_INLINE constexpr Vec3 operator*(Vec3 a, double s) { return a *= s; }
TMS_HD TMS_INLINE constexpr Vec3 operator/(const Vec3& a, double s) { return {a.x / s, a.y / s, a.z / s}; }
TMS_HD TMS_INLINE constexpr bool operator==(const Vec3& a, const Vec3& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}

TMS_HD TMS_INLINE constexpr double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
TMS_HD TMS_INLINE constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
TMS_HD TMS_INLINE constexpr double norm2(const Vec3& a) { return dot(a, a); }
TMS_HD TMS_INLINE double norm(const Vec3& a) { return std::sqrt(norm2(a)); }

// A 3-vector in single precision: storage only (a field kept in float where the physics allows it,
// tms/core/storage.hpp); arithmetic is done on Vec3.
struct Vec3f {
  float x = 0.0f, y = 0.0f, z = 0.0f;
  TMS_HD TMS_INLINE constexpr Vec3f() = default;
  TMS_HD TMS_INLINE constexpr Vec3f(float a, float b, float c) : x(a), y(b), z(c) {}
  TMS_HD TMS_INLINE constexpr explicit Vec3f(const Vec3& v)
      : x(static_cast<float>(v.x)), y(static_cast<float>(v.y)), z(static_cast<float>(v.z)) {}
  TMS_HD TMS_INLINE constexpr explicit operator Vec3() const { return {x, y, z}; }
};

// Symmetric 3x3 matrix (xx, yy, zz, xy, xz, yz): the per-particle implicit damping tensor.
struct Sym3 {
  double xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;

  TMS_HD TMS_INLINE constexpr Sym3& operator+=(const Sym3& o) {
    xx += o.xx; yy += o.yy; zz += o.zz; xy += o.xy; xz += o.xz; yz += o.yz;
    return *this;
  }
  // c_t I + (c_n - c_t) n n^T: a dashpot with normal coefficient c_n and tangential c_t.
  TMS_HD TMS_INLINE static constexpr Sym3 dashpot(const Vec3& n, double c_n, double c_t) {
    const double d = c_n - c_t;
    return {c_t + d * n.x * n.x, c_t + d * n.y * n.y, c_t + d * n.z * n.z,
            d * n.x * n.y,       d * n.x * n.z,       d * n.y * n.z};
  }
  TMS_HD TMS_INLINE constexpr Vec3 operator*(const Vec3& v) const {
    return {xx * v.x + xy * v.y + xz * v.z, xy * v.x + yy * v.y + yz * v.z, xz * v.x + yz * v.y + zz * v.z};
  }
  TMS_HD TMS_INLINE constexpr void add_diagonal(double s) { xx += s; yy += s; zz += s; }
  // Solves this * x = b (this is symmetric positive definite where it is used: m I + dt C).
  TMS_HD TMS_INLINE constexpr Vec3 solve(const Vec3& b) const {
    const double c00 = yy * zz - yz * yz, c01 = xz * yz - xy * zz, c02 = xy * yz - xz * yy;
    const double c11 = xx * zz - xz * xz, c12 = xy * xz - xx * yz, c22 = xx * yy - xy * xy;
    const double det = xx * c00 + xy * c01 + xz * c02;
    return {(c00 * b.x + c01 * b.y + c02 * b.z) / det, (c01 * b.x + c11 * b.y + c12 * b.z) / det,
            (c02 * b.x + c12 * b.y + c22 * b.z) / det};
  }
};

}  // namespace tms
