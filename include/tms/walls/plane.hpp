// tms/walls/plane.hpp: an infinite plane, a half-space: the particles live on the side its normal
// points to. A particle whose centre has crossed the plane still gets the overlap R - d with d < 0
// (pushed back), so a plane cannot be passed through. A substrate, a floor, a punch over a die.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "tms/config.hpp"
#include "tms/core/vec3.hpp"
#include "tms/walls/wall_geometry.hpp"

namespace tms {

struct Plane {
  Vec3 point;               // a point of the plane, the reference point of its torque [m]
  Vec3 normal{0, 0, 1};     // unit normal toward the particles (normalised when the wall is added)

  static constexpr const char* name = "plane";
  static constexpr bool flat = true;

  static TMS_HD TMS_INLINE WallSurface nearest(const Plane& w, const Vec3& x) {
    return {-w.normal, dot(x - w.point, w.normal)};  // signed height above the plane
  }
  static Vec3 reference_point(const Plane& w) { return w.point; }
  static Vec3 face_normal(const Plane& w) { return w.normal; }
  static double area(const Plane&) { return 0.0; }  // infinite: a punch's area must be given
  static void translate(Plane& w, const Vec3& d) { w.point += d; }
  static void prepare(Plane& w, const std::string& who) {
    detail::finite_or_throw(w.point, who, "point");
    w.normal = detail::unit_or_throw(w.normal, who, "normal");
  }
  // A square of side 1.5 x the box's diagonal about the box centre's projection onto the plane.
  static void outline(const Plane& w, const Vec3& lower, const Vec3& upper, std::vector<std::vector<Vec3>>& polygons) {
    const Vec3 mid = 0.5 * (lower + upper);
    const Vec3 centre = mid - dot(mid - w.point, w.normal) * w.normal;
    const double h = 0.75 * norm(upper - lower);
    Vec3 u, v;
    detail::tangent_basis(w.normal, u, v);
    polygons.push_back({centre - h * u - h * v, centre + h * u - h * v, centre + h * u + h * v, centre - h * u + h * v});
  }
};

static_assert(FlatWallGeometry<Plane>, "tms::Plane must satisfy tms::FlatWallGeometry");

}  // namespace tms
