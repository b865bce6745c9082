// tms/sample/container.hpp: the vessel a green body is packed in (a cylinder, a box or a sphere): its
// volume, whether a sphere fits inside, the nearest point inside, and uniform random points. Plain data,
// copied into the packing's kernels.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "tms/config.hpp"
#include "tms/core/vec3.hpp"

namespace tms {

// The vessel a packing fills. Plain data (copied into kernels). Shapes:
//   cylinder: axis z through x = y = 0, 0 <= z <= height (as /work/shared/data's packed beds);
//   box:      lower <= x <= upper;
//   sphere:   |x - centre| <= radius.
struct Container {
  enum class Shape { cylinder, box, sphere };
  Shape shape = Shape::cylinder;
  double radius = 0;  // cylinder and sphere [m]
  double height = 0;  // cylinder [m]
  Vec3 lower, upper;  // box corners [m]
  Vec3 centre;        // sphere centre [m]

  static Container cylinder(double radius, double height) {
    Container c;
    c.shape = Shape::cylinder;
    c.radius = radius;
    c.height = height;
    return c;
  }
  static Container box(const Vec3& lower, const Vec3& upper) {
    Container c;
    c.shape = Shape::box;
    c.lower = lower;
    c.upper = upper;
    return c;
  }
  static Container sphere(const Vec3& centre, double radius) {
    Container c;
    c.shape = Shape::sphere;
    c.centre = centre;
    c.radius = radius;
    return c;
  }

  double volume() const {
    switch (shape) {
      case Shape::cylinder: return std::numbers::pi * radius * radius * height;
      case Shape::box: return (upper.x - lower.x) * (upper.y - lower.y) * (upper.z - lower.z);
      case Shape::sphere: return 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
    }
    return 0;
  }
  // The largest radius of a sphere that fits inside (half the smallest extent).
  double inner_size() const {
    switch (shape) {
      case Shape::cylinder: return std::min(radius, 0.5 * height);
      case Shape::box:
        return 0.5 * std::min({upper.x - lower.x, upper.y - lower.y, upper.z - lower.z});
      case Shape::sphere: return radius;
    }
    return 0;
  }
  // Throws std::invalid_argument unless the dimensions are finite and positive.
  void validate(const char* who) const {
    const auto bad = [&](const char* what, double v) {
      throw std::invalid_argument(std::string(who) + ": container " + what + " must be finite and > 0, got " +
                                  std::to_string(v) + " m");
    };
    switch (shape) {
      case Shape::cylinder:
        if (!(radius > 0) || !std::isfinite(radius)) bad("radius", radius);
        if (!(height > 0) || !std::isfinite(height)) bad("height", height);
        break;
      case Shape::box: {
        const Vec3 e = upper - lower;
        if (!(e.x > 0) || !std::isfinite(e.x)) bad("extent along x (upper.x - lower.x)", e.x);
        if (!(e.y > 0) || !std::isfinite(e.y)) bad("extent along y (upper.y - lower.y)", e.y);
        if (!(e.z > 0) || !std::isfinite(e.z)) bad("extent along z (upper.z - lower.z)", e.z);
        break;
      }
      case Shape::sphere:
        if (!(radius > 0) || !std::isfinite(radius)) bad("radius", radius);
        if (!std::isfinite(centre.x + centre.y + centre.z)) bad("centre", centre.x + centre.y + centre.z);
        break;
    }
  }

  // Does a sphere of radius r at x lie inside (within `slack` of the wall)?
  TMS_HD TMS_INLINE bool contains(const Vec3& x, double r, double slack = 0) const {
    switch (shape) {
      case Shape::cylinder:
        return std::sqrt(x.x * x.x + x.y * x.y) + r <= radius + slack && x.z - r >= -slack &&
               x.z + r <= height + slack;
      case Shape::box:
        return x.x - r >= lower.x - slack && x.x + r <= upper.x + slack && x.y - r >= lower.y - slack &&
               x.y + r <= upper.y + slack && x.z - r >= lower.z - slack && x.z + r <= upper.z + slack;
      case Shape::sphere: return norm(x - centre) + r <= radius + slack;
    }
    return false;
  }

  // The nearest point to x where a sphere of radius r lies inside (x itself if it does).
  TMS_HD TMS_INLINE Vec3 push_inside(Vec3 x, double r) const {
    const auto clamp = [](double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); };
    switch (shape) {
      case Shape::cylinder: {
        const double rho = std::sqrt(x.x * x.x + x.y * x.y), rmax = radius - r;
        if (rho > rmax) {
          const double f = rmax / rho;
          x.x *= f;
          x.y *= f;
        }
        x.z = clamp(x.z, r, height - r);
        return x;
      }
      case Shape::box:
        return {clamp(x.x, lower.x + r, upper.x - r), clamp(x.y, lower.y + r, upper.y - r),
                clamp(x.z, lower.z + r, upper.z - r)};
      case Shape::sphere: {
        const Vec3 d = x - centre;
        const double rho = norm(d), rmax = radius - r;
        return rho > rmax ? centre + (rmax / rho) * d : x;
      }
    }
    return x;
  }

  // A point uniformly distributed where a sphere of radius r fits, from three uniform numbers in [0, 1).
  TMS_HD TMS_INLINE Vec3 point(double u1, double u2, double u3, double r) const {
    switch (shape) {
      case Shape::cylinder: {
        const double rho = (radius - r) * std::sqrt(u1), phi = 2.0 * std::numbers::pi * u2;
        return {rho * std::cos(phi), rho * std::sin(phi), r + (height - 2.0 * r) * u3};
      }
      case Shape::box:
        return {lower.x + r + (upper.x - lower.x - 2.0 * r) * u1, lower.y + r + (upper.y - lower.y - 2.0 * r) * u2,
                lower.z + r + (upper.z - lower.z - 2.0 * r) * u3};
      case Shape::sphere: {
        const double rho = (radius - r) * std::cbrt(u1), c = 2.0 * u2 - 1.0, s = std::sqrt(1.0 - c * c),
                     phi = 2.0 * std::numbers::pi * u3;
        return centre + Vec3{rho * s * std::cos(phi), rho * s * std::sin(phi), rho * c};
      }
    }
    return Vec3{};
  }
};

}  // namespace tms
