// tms/walls/wall_geometry.hpp: what a wall's shape is to the core (the concept WallGeometry) and what
// it tells about one particle: the nearest point of its surface (WallSurface). The shapes of the
// library, each in a header of its own: tms::Plane (plane.hpp), tms::Disc (disc.hpp), tms::Rectangle
// (rectangle.hpp), tms::CylinderWall (cylinder.hpp). A shape of one's own is a struct like them.
//
// A shape is a trivially copyable aggregate of SI numbers (copied into kernels) with
//   static constexpr const char* name;                    "plane", ... (messages, output)
//   static constexpr bool flat;                           it has one face normal (it may be a punch)
//   static TMS_HD WallSurface nearest(const G&, Vec3 x);   the surface point nearest to centre x
//   static Vec3 reference_point(const G&);                the point torques are taken about [m]
//   static void translate(G&, Vec3 d);                    moves the shape by d [m]
//   static void prepare(G&, const std::string& who);      normalises directions; throws
//                                                         std::invalid_argument naming a bad value
//   static void outline(const G&, const Vec3& lower, const Vec3& upper, std::vector<std::vector<Vec3>>& polygons);
//                                                         polygons that draw it (ParaView), an infinite
//                                                         shape cut to the box [lower, upper]
// and, where flat: face_normal(g) (unit, pointing to the particles' side) and area(g) [m^2] (0 for an
// infinite plane).
#pragma once

#include <cmath>
#include <concepts>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "tms/config.hpp"
#include "tms/core/vec3.hpp"

namespace tms {

// The nearest point of a wall's surface to a particle's centre, as the contact law sees it: the wall
// is the pair's j, so `direction` is the pair's n (from the particle toward the wall) and the overlap
// is R_i - distance.
struct WallSurface {
  Vec3 direction{0, 0, -1};  // unit vector from the centre toward the nearest surface point
  // From the centre to the surface along `direction` [m]: negative for a half-space (a plane, a
  // cylinder) whose surface the centre has crossed; HUGE_VAL where the particle cannot touch the wall
  // (beyond the ends of a finite cylinder).
  double distance = HUGE_VAL;
};

template <class G>
concept WallGeometry = std::is_trivially_copyable_v<G> && std::is_default_constructible_v<G> &&
    requires(const G& g, G& m, const Vec3& x, std::vector<std::vector<Vec3>>& polygons) {
      { G::name } -> std::convertible_to<const char*>;
      { G::flat } -> std::convertible_to<bool>;
      { G::nearest(g, x) } -> std::same_as<WallSurface>;
      { G::reference_point(g) } -> std::same_as<Vec3>;
      G::translate(m, x);
      G::prepare(m, std::string{});
      G::outline(g, x, x, polygons);
    };

// A flat shape also has a face normal and an area: it may be force-controlled (a punch).
template <class G>
concept FlatWallGeometry = WallGeometry<G> && G::flat && requires(const G& g) {
  { G::face_normal(g) } -> std::same_as<Vec3>;
  { G::area(g) } -> std::convertible_to<double>;
};

namespace detail {

// v / |v|, refusing a zero, infinite or NaN vector with `who` and the vector's name in the message.
inline Vec3 unit_or_throw(const Vec3& v, const std::string& who, const char* name) {
  const double l = norm(v);
  if (!(l > 0) || !std::isfinite(l))
    throw std::invalid_argument(who + ": " + name + " = (" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " +
                                std::to_string(v.z) + ") is not a direction; allowed: a finite, nonzero vector");
  return (1.0 / l) * v;
}
inline void finite_or_throw(const Vec3& v, const std::string& who, const char* name) {
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
    throw std::invalid_argument(who + ": " + name + " has a component that is not finite; allowed: finite (m)");
}
inline void positive_or_throw(double v, const std::string& who, const char* name, const char* range = "finite and > 0 m") {
  if (!(v > 0) || !std::isfinite(v))
    throw std::invalid_argument(who + ": " + name + " = " + std::to_string(v) + " is out of range; allowed: " + range);
}
// Two unit vectors u, v with (u, v, n) right-handed and orthonormal (n a unit vector).
inline void tangent_basis(const Vec3& n, Vec3& u, Vec3& v) {
  const Vec3 a = std::fabs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  u = cross(n, a);
  u = (1.0 / norm(u)) * u;
  v = cross(n, u);
}
// A regular polygon of `sides` corners about `centre` in the plane spanned by the unit vectors u, v.
inline std::vector<Vec3> circle_polygon(const Vec3& centre, const Vec3& u, const Vec3& v, double radius, int sides = 64) {
  std::vector<Vec3> out;
  out.reserve(static_cast<std::size_t>(sides));
  for (int k = 0; k < sides; ++k) {
    const double a = 2.0 * 3.14159265358979323846 * k / sides;
    out.push_back(centre + radius * std::cos(a) * u + radius * std::sin(a) * v);
  }
  return out;
}

}  // namespace detail

}  // namespace tms
