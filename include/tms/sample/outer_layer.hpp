// tms/sample/outer_layer.hpp: which particles see the furnace (MODEL.md 6, paper section 2.4.1).
// Host functions, run once at t = 0; the choice is kept for the whole run (as MUSEN does). They set
// tms::flag::outer, which the radiation and convection mechanisms read, and clear it elsewhere.
//
// Paper rule (cylinder, axis z): N_outer = A_sample / (pi R0^2) (eq. 23: each outer particle receives
// the furnace flux through its projected area pi R0^2, R0 the radius before the 1.5 % scaling). The
// particles farthest from the axis form the side layer, those farthest from the mid-plane the base
// layers; both are drawn from their sorted lists in the ratio of the side area to the base area
// (2 pi r h : 2 pi r^2, i.e. 2/3 side when h = 2r) until their union holds N_outer (the lists meet
// at the rims, so the union is smaller than the two counts' sum).
//
// Simple alternative: every particle whose centre lies within one diameter (2 R_i) of the bounding
// surface.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "tms/core/particles.hpp"
#include "tms/core/vec3.hpp"

namespace tms {

// A closed cylinder with its axis along z.
struct Cylinder {
  Vec3 centre;        // centre of the cylinder (on the axis, at mid-height) [m]
  double radius = 0;  // [m]
  double height = 0;  // [m]

  double side_area() const { return 2.0 * 3.14159265358979323846 * radius * height; }
  double base_area() const { return 2.0 * 3.14159265358979323846 * radius * radius; }  // both bases
  double surface_area() const { return side_area() + base_area(); }
};

// What a selection did.
struct OuterLayerReport {
  std::size_t target = 0;  // N_outer asked for (paper rule), or 0 (shell rule)
  std::size_t side = 0;    // particles in the side set
  std::size_t base = 0;    // particles in the base set (both bases)
  std::size_t both = 0;    // in both sets (rims)
  std::size_t outer = 0;   // union = particles now flagged outer
};

// The cylinder that just encloses the spheres, with its axis through (axis_x, axis_y): radius
// max(rho_i + R_i), height from min(z_i - R_i) to max(z_i + R_i).
inline Cylinder bounding_cylinder(const std::vector<Vec3>& position, const std::vector<double>& radius,
                                  double axis_x = 0.0, double axis_y = 0.0) {
  if (position.empty() || radius.size() != position.size())
    throw std::invalid_argument("bounding_cylinder: needs at least one particle and one radius per position");
  double r = 0, z_lo = position[0].z - radius[0], z_hi = position[0].z + radius[0];
  for (std::size_t i = 0; i < position.size(); ++i) {
    r = std::max(r, std::hypot(position[i].x - axis_x, position[i].y - axis_y) + radius[i]);
    z_lo = std::min(z_lo, position[i].z - radius[i]);
    z_hi = std::max(z_hi, position[i].z + radius[i]);
  }
  return {{axis_x, axis_y, 0.5 * (z_lo + z_hi)}, r, z_hi - z_lo};
}
inline Cylinder bounding_cylinder(const ParticleSet& p, double axis_x = 0.0, double axis_y = 0.0) {
  return bounding_cylinder(p.position, p.radius, axis_x, axis_y);
}

// N_outer = A_sample / (pi R0^2), rounded to the nearest integer (eq. 23).
inline std::size_t outer_layer_count(const Cylinder& c, double unscaled_radius) {
  if (!(c.radius > 0 && c.height > 0) || !std::isfinite(c.radius) || !std::isfinite(c.height)) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "outer_layer_count: cylinder radius = %g m, height = %g m; allowed: finite and > 0",
                  c.radius, c.height);
    throw std::invalid_argument(buf);
  }
  if (!(unscaled_radius > 0) || !std::isfinite(unscaled_radius)) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "outer_layer_count: unscaled_radius R0 = %g m; allowed: finite and > 0",
                  unscaled_radius);
    throw std::invalid_argument(buf);
  }
  const double projected_area = 3.14159265358979323846 * unscaled_radius * unscaled_radius;  // A_p (eq. 4)
  return static_cast<std::size_t>(std::llround(c.surface_area() / projected_area));
}

// Paper rule on positions; sets/clears flag::outer in `flags` (resized to the positions if shorter).
inline OuterLayerReport mark_outer_layer(const std::vector<Vec3>& position, std::vector<unsigned>& flags,
                                         const Cylinder& c, double unscaled_radius) {
  const std::size_t n = position.size();
  const std::size_t target = outer_layer_count(c, unscaled_radius);
  if (target > n) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "mark_outer_layer: N_outer = A_sample / (pi R0^2) = %zu exceeds the %zu particles "
                  "(check R0 = %g m, the radius before scaling, and the cylinder)",
                  target, n, unscaled_radius);
    throw std::invalid_argument(buf);
  }
  if (flags.size() < n) flags.resize(n, 0u);

  // Both lists, farthest first; ties by index, so the result does not depend on the sort.
  std::vector<double> axis_distance(n), plane_distance(n);
  for (std::size_t i = 0; i < n; ++i) {
    axis_distance[i] = std::hypot(position[i].x - c.centre.x, position[i].y - c.centre.y);
    plane_distance[i] = std::abs(position[i].z - c.centre.z);
  }
  auto sorted = [n](const std::vector<double>& d) {
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&d](std::size_t a, std::size_t b) { return d[a] > d[b]; });
    return order;
  };
  const std::vector<std::size_t> side_list = sorted(axis_distance), base_list = sorted(plane_distance);

  // Draw from the list that lags its area share, until the union holds N_outer.
  const double side_share = c.side_area() / c.surface_area();
  std::vector<unsigned char> in_side(n, 0), in_base(n, 0);
  OuterLayerReport report;
  report.target = target;
  while (report.outer < target) {
    const double drawn = static_cast<double>(report.side + report.base + 1);
    const bool take_side = static_cast<double>(report.side) < side_share * drawn;
    if (take_side) {
      const std::size_t i = side_list[report.side++];
      in_side[i] = 1;
      if (in_base[i]) ++report.both; else ++report.outer;
    } else {
      const std::size_t i = base_list[report.base++];
      in_base[i] = 1;
      if (in_side[i]) ++report.both; else ++report.outer;
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    flags[i] = (in_side[i] || in_base[i]) ? (flags[i] | flag::outer) : (flags[i] & ~flag::outer);
  return report;
}
inline OuterLayerReport mark_outer_layer(ParticleSet& p, const Cylinder& c, double unscaled_radius) {
  p.complete();
  return mark_outer_layer(p.position, p.flags, c, unscaled_radius);
}

// Simple alternative: flag every particle whose centre is within `thickness_in_diameters` diameters
// (2 R_i each, default one) of the cylinder's side or bases.
inline OuterLayerReport mark_surface_shell(const std::vector<Vec3>& position, const std::vector<double>& radius,
                                           std::vector<unsigned>& flags, const Cylinder& c,
                                           double thickness_in_diameters = 1.0) {
  const std::size_t n = position.size();
  if (radius.size() != n) throw std::invalid_argument("mark_surface_shell: needs one radius per position");
  if (!(thickness_in_diameters > 0) || !std::isfinite(thickness_in_diameters)) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "mark_surface_shell: thickness_in_diameters = %g; allowed: finite and > 0",
                  thickness_in_diameters);
    throw std::invalid_argument(buf);
  }
  if (flags.size() < n) flags.resize(n, 0u);
  OuterLayerReport report;
  for (std::size_t i = 0; i < n; ++i) {
    const double shell = thickness_in_diameters * 2.0 * radius[i];
    const bool side = c.radius - std::hypot(position[i].x - c.centre.x, position[i].y - c.centre.y) <= shell;
    const bool base = 0.5 * c.height - std::abs(position[i].z - c.centre.z) <= shell;
    report.side += side;
    report.base += base;
    report.both += side && base;
    report.outer += side || base;
    flags[i] = (side || base) ? (flags[i] | flag::outer) : (flags[i] & ~flag::outer);
  }
  return report;
}
inline OuterLayerReport mark_surface_shell(ParticleSet& p, const Cylinder& c, double thickness_in_diameters = 1.0) {
  p.complete();
  return mark_surface_shell(p.position, p.radius, p.flags, c, thickness_in_diameters);
}

}  // namespace tms
