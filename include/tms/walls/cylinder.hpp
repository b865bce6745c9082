// tms/walls/cylinder.hpp: a circular cylinder, a half-space in the radial direction: particles inside
// it (a die, a container) or outside it (a pin, a rod). A particle whose centre has crossed the
// surface still gets the overlap R - d with d < 0 (pushed back). Infinite along its axis, or of a
// finite length, open-ended (no end caps, no contact at the rims: a particle whose centre lies beyond
// an end does not see it; close the ends with planes or discs).
//
// The contact laws see the wall as flat (effective radius R_i, docs/walls.md): the cylinder's own
// curvature is left out, which holds while R_i is small against its radius.
#pragma once

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "tms/config.hpp"
#include "tms/core/vec3.hpp"
#include "tms/walls/wall_geometry.hpp"

namespace tms {

struct CylinderWall {
  enum Side : unsigned char { inside = 0, outside = 1 };

  Vec3 point;            // a point of the axis (a finite cylinder starts here), the reference point of its torque [m]
  Vec3 axis{0, 0, 1};    // unit axis (normalised when the wall is added)
  double radius = 0;     // [m]
  double length = 0;     // along the axis from `point` [m]; 0: infinite both ways
  Side side = inside;    // where the particles are

  static constexpr const char* name = "cylinder";
  static constexpr bool flat = false;

  static TMS_HD TMS_INLINE WallSurface nearest(const CylinderWall& w, const Vec3& x) {
    const Vec3 d = x - w.point;
    const double along = dot(d, w.axis);
    if (w.length > 0 && (along < 0 || along > w.length)) return {};  // beyond an end: no contact
    const Vec3 radial = d - along * w.axis;
    const double rho = std::sqrt(norm2(radial));
    Vec3 out;  // unit radial direction (any perpendicular one on the axis itself)
    if (rho > 0) {
      out = (1.0 / rho) * radial;
    } else {
      const Vec3 a = std::fabs(w.axis.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
      out = cross(w.axis, a);
      out = (1.0 / std::sqrt(norm2(out))) * out;
    }
    if (w.side == inside) return {out, w.radius - rho};
    return {-out, rho - w.radius};
  }
  static Vec3 reference_point(const CylinderWall& w) { return w.point; }
  static void translate(CylinderWall& w, const Vec3& d) { w.point += d; }
  static void prepare(CylinderWall& w, const std::string& who) {
    detail::finite_or_throw(w.point, who, "point");
    w.axis = detail::unit_or_throw(w.axis, who, "axis");
    detail::positive_or_throw(w.radius, who, "radius");
    if (!(w.length >= 0) || !std::isfinite(w.length))
      throw std::invalid_argument(who + ": length = " + std::to_string(w.length) +
                                  " is out of range; allowed: finite and >= 0 m (0: infinite)");
    if (w.side != inside && w.side != outside)
      throw std::invalid_argument(who + ": side = " + std::to_string(int(w.side)) + " is out of range; allowed: "
                                  "CylinderWall::inside or CylinderWall::outside");
  }
  // The side as quads between two rings of 64 corners: its length, or where an infinite one crosses
  // the box [lower, upper] (the corners' projections onto the axis).
  static void outline(const CylinderWall& w, const Vec3& lower, const Vec3& upper,
                      std::vector<std::vector<Vec3>>& polygons) {
    double s0 = 0, s1 = w.length;
    if (!(w.length > 0)) {
      s0 = HUGE_VAL, s1 = -HUGE_VAL;
      for (int c = 0; c < 8; ++c) {
        const Vec3 corner{(c & 1) ? upper.x : lower.x, (c & 2) ? upper.y : lower.y, (c & 4) ? upper.z : lower.z};
        const double s = dot(corner - w.point, w.axis);
        s0 = std::fmin(s0, s), s1 = std::fmax(s1, s);
      }
    }
    Vec3 u, v;
    detail::tangent_basis(w.axis, u, v);
    const std::vector<Vec3> a = detail::circle_polygon(w.point + s0 * w.axis, u, v, w.radius);
    const std::vector<Vec3> b = detail::circle_polygon(w.point + s1 * w.axis, u, v, w.radius);
    for (std::size_t k = 0; k < a.size(); ++k) {
      const std::size_t l = (k + 1) % a.size();
      polygons.push_back({a[k], a[l], b[l], b[k]});
    }
  }
};

static_assert(WallGeometry<CylinderWall>, "tms::CylinderWall must satisfy tms::WallGeometry");

}  // namespace tms
