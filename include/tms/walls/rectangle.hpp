// tms/walls/rectangle.hpp: a finite flat rectangle, a thin sheet touched from either side: the nearest
// point of the rectangle (its face, an edge or a corner) gives the contact. A plate, a punch face.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "tms/config.hpp"
#include "tms/core/vec3.hpp"
#include "tms/walls/wall_geometry.hpp"

namespace tms {

struct Rectangle {
  Vec3 centre;            // the reference point of its torque [m]
  Vec3 normal{0, 0, 1};   // unit normal of the face (normalised when the wall is added)
  Vec3 axis{1, 0, 0};     // direction of the sides of `length` (made perpendicular to the normal and unit when added)
  double length = 0;      // along `axis` [m]
  double width = 0;       // along normal x axis [m]

  static constexpr const char* name = "rectangle";
  static constexpr bool flat = true;

  TMS_HD TMS_INLINE Vec3 second_axis() const { return cross(normal, axis); }

  static TMS_HD TMS_INLINE WallSurface nearest(const Rectangle& w, const Vec3& x) {
    const Vec3 d = x - w.centre;
    const Vec3 v = w.second_axis();
    const double a = dot(d, w.axis), b = dot(d, v), height = dot(d, w.normal);
    const double ha = 0.5 * w.length, hb = 0.5 * w.width;
    const double ca = a < -ha ? -ha : (a > ha ? ha : a), cb = b < -hb ? -hb : (b > hb ? hb : b);
    if (ca == a && cb == b) return {height >= 0 ? -w.normal : w.normal, std::fabs(height)};  // over the face
    const Vec3 to = (w.centre + ca * w.axis + cb * v) - x;  // to the nearest point of an edge or corner
    const double l = norm(to);
    return {l > 0 ? (1.0 / l) * to : -w.normal, l};
  }
  static Vec3 reference_point(const Rectangle& w) { return w.centre; }
  static Vec3 face_normal(const Rectangle& w) { return w.normal; }
  static double area(const Rectangle& w) { return w.length * w.width; }
  static void translate(Rectangle& w, const Vec3& d) { w.centre += d; }
  static void prepare(Rectangle& w, const std::string& who) {
    detail::finite_or_throw(w.centre, who, "centre");
    w.normal = detail::unit_or_throw(w.normal, who, "normal");
    const Vec3 a = w.axis - dot(w.axis, w.normal) * w.normal;
    w.axis = detail::unit_or_throw(a, who, "axis (its part perpendicular to the normal)");
    detail::positive_or_throw(w.length, who, "length");
    detail::positive_or_throw(w.width, who, "width");
  }
  static void outline(const Rectangle& w, const Vec3&, const Vec3&, std::vector<std::vector<Vec3>>& polygons) {
    const Vec3 u = 0.5 * w.length * w.axis, v = 0.5 * w.width * w.second_axis();
    polygons.push_back({w.centre - u - v, w.centre + u - v, w.centre + u + v, w.centre - u + v});
  }
};

static_assert(FlatWallGeometry<Rectangle>, "tms::Rectangle must satisfy tms::FlatWallGeometry");

}  // namespace tms
