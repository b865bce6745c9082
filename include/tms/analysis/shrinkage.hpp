// tms/analysis/shrinkage.hpp: the sample's size and its shrinkage (MODEL.md 8, paper eq. 28), host.
//
// The sample is a cylinder with its axis along z. Its axis passes through the centroid of the
// particle centres (x, y). Sizes come from the outermost particles, averaged over the k most extreme
// ones (k = ceil(0.25 n^(2/3)), a fraction of one surface layer) so that one protruding particle does
// not set them:
//   height   = <z_i + R_i> over the k highest  -  <z_i - R_i> over the k lowest
//   diameter = 2 <rho_i + R_i> over the k farthest from the axis in the mid-height slab
//              (centres within slab_fraction of the centre span of mid-height)
//   volume   = pi diameter^2 height / 4
// Uniform scaling of the centres about the centroid by s changes every averaged centre distance by s
// exactly (the ranking is kept), which is what the tests use.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "tms/core/particles.hpp"
#include "tms/core/vec3.hpp"

namespace tms {

struct SampleDimensions {
  Vec3 centre;          // on the axis at mid-height [m]
  double diameter = 0;  // mid-height diameter D [m]
  double height = 0;    // H [m]
  double volume = 0;    // pi D^2 H / 4 [m^3]
};

inline std::size_t extreme_count(std::size_t n) {
  const std::size_t k = static_cast<std::size_t>(std::ceil(0.25 * std::pow(static_cast<double>(n), 2.0 / 3.0)));
  return std::max<std::size_t>(1, std::min(k, n));
}

namespace detail {
// Mean of the k largest values (partially sorted copy).
inline double mean_of_largest(std::vector<double> v, std::size_t k) {
  k = std::min(k, v.size());
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k - 1), v.end(), std::greater<double>());
  std::sort(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), std::greater<double>());  // fixed summation order
  double s = 0;
  for (std::size_t i = 0; i < k; ++i) s += v[i];
  return s / static_cast<double>(k);
}
}  // namespace detail

inline SampleDimensions sample_dimensions(const ParticleSet& p, double slab_fraction = 0.1) {
  const std::size_t n = p.size();
  if (n == 0) throw std::invalid_argument("sample_dimensions: no particles");
  double cx = 0, cy = 0, zlo = p.position[0].z, zhi = p.position[0].z;
  for (const auto& x : p.position) {
    cx += x.x, cy += x.y;
    zlo = std::min(zlo, x.z), zhi = std::max(zhi, x.z);
  }
  cx /= static_cast<double>(n), cy /= static_cast<double>(n);
  const std::size_t k = extreme_count(n);
  std::vector<double> top(n), bottom(n);
  for (std::size_t i = 0; i < n; ++i) {
    top[i] = p.position[i].z + p.radius[i];
    bottom[i] = -(p.position[i].z - p.radius[i]);
  }
  SampleDimensions d;
  d.height = detail::mean_of_largest(top, k) + detail::mean_of_largest(bottom, k);
  const double zmid = 0.5 * (zlo + zhi), half = slab_fraction * (zhi - zlo);
  std::vector<double> ring;
  for (std::size_t i = 0; i < n; ++i)
    if (std::abs(p.position[i].z - zmid) <= half)
      ring.push_back(std::hypot(p.position[i].x - cx, p.position[i].y - cy) + p.radius[i]);
  if (ring.empty())
    for (std::size_t i = 0; i < n; ++i) ring.push_back(std::hypot(p.position[i].x - cx, p.position[i].y - cy) + p.radius[i]);
  d.diameter = 2.0 * detail::mean_of_largest(ring, extreme_count(ring.size()));
  d.centre = {cx, cy, zmid};
  d.volume = 0.25 * std::numbers::pi * d.diameter * d.diameter * d.height;
  return d;
}

// S_r = (D_0 - D_t) / D_0 (eq. 28); the same form for the height (axial shrinkage).
inline double shrinkage(double initial_size, double size) {
  if (!(initial_size > 0)) throw std::invalid_argument("shrinkage: initial size must be > 0");
  return (initial_size - size) / initial_size;
}
inline double radial_shrinkage(const SampleDimensions& initial, const SampleDimensions& now) {
  return shrinkage(initial.diameter, now.diameter);
}
inline double axial_shrinkage(const SampleDimensions& initial, const SampleDimensions& now) {
  return shrinkage(initial.height, now.height);
}

}  // namespace tms
