// tms/walls/disc.hpp: a finite flat disc, a thin sheet touched from either side: the nearest point
// of the disc (its face, or its rim where a particle's centre projects outside it) gives the contact,
// so a particle rolling off the edge meets the rim as a sphere meets an edge. A punch face, a lid.
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "tms/config.hpp"
#include "tms/core/vec3.hpp"
#include "tms/walls/wall_geometry.hpp"

namespace tms {

struct Disc {
  Vec3 centre;            // the reference point of its torque [m]
  Vec3 normal{0, 0, 1};   // unit normal of the face (normalised when the wall is added); a punch presses along it
  double radius = 0;      // [m]

  static constexpr const char* name = "disc";
  static constexpr bool flat = true;

  static TMS_HD TMS_INLINE WallSurface nearest(const Disc& w, const Vec3& x) {
    const Vec3 d = x - w.centre;
    const double height = dot(d, w.normal);
    const Vec3 in_plane = d - height * w.normal;
    const double r2 = norm2(in_plane);
    if (r2 <= w.radius * w.radius) {  // over the face
      return {height >= 0 ? -w.normal : w.normal, std::fabs(height)};
    }
    const Vec3 rim = w.centre + (w.radius / std::sqrt(r2)) * in_plane;  // nearest point of the rim
    const Vec3 to = rim - x;
    const double l = norm(to);
    return {l > 0 ? (1.0 / l) * to : -w.normal, l};
  }
  static Vec3 reference_point(const Disc& w) { return w.centre; }
  static Vec3 face_normal(const Disc& w) { return w.normal; }
  static double area(const Disc& w) { return std::numbers::pi * w.radius * w.radius; }
  static void translate(Disc& w, const Vec3& d) { w.centre += d; }
  static void prepare(Disc& w, const std::string& who) {
    detail::finite_or_throw(w.centre, who, "centre");
    w.normal = detail::unit_or_throw(w.normal, who, "normal");
    detail::positive_or_throw(w.radius, who, "radius");
  }
  static void outline(const Disc& w, const Vec3&, const Vec3&, std::vector<std::vector<Vec3>>& polygons) {
    Vec3 u, v;
    detail::tangent_basis(w.normal, u, v);
    polygons.push_back(detail::circle_polygon(w.centre, u, v, w.radius));
  }
};

static_assert(FlatWallGeometry<Disc>, "tms::Disc must satisfy tms::FlatWallGeometry");

}  // namespace tms
