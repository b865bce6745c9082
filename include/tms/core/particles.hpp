// tms/core/particles.hpp: particles on the host (ParticleSet, what samples and io produce and
// consume) and the flags they carry. The backend-resident storage is tms/core/particle_arrays.hpp.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "tms/core/vec3.hpp"

namespace tms {

// Bit flags per particle.
namespace flag {
inline constexpr unsigned outer = 1u << 0;   // in the outer layer: radiation and convection act (MODEL.md 6)
inline constexpr unsigned defect = 1u << 1;  // borders an artificial pore (for output)
inline constexpr unsigned fixed = 1u << 2;   // does not move (walls, probes); still exchanges heat
}  // namespace flag

// The values of one user field (tms/core/fields.hpp) for every particle, on the host: `components`
// doubles per particle (3 for a vector), particle by particle.
struct FieldValues {
  std::string name;
  unsigned components = 1;
  std::vector<double> values;
};

// Host-side particles, structure of arrays, SI units: the core state fields (tms/core/fields.hpp,
// CoreStateFields) as members, user fields by name in `fields`. Velocities, angular velocities,
// temperatures, materials and flags may be left empty: `complete()` fills them with defaults (at rest,
// 298.15 K, material 0, no flags). A user field left out takes its tag's default when uploaded.
struct ParticleSet {
  std::vector<Vec3> position;          // [m]
  std::vector<double> radius;          // [m]
  std::vector<Vec3> velocity;          // [m/s]
  std::vector<Vec3> angular_velocity;  // [rad/s]
  std::vector<double> temperature;     // [K]
  std::vector<int> material;           // index into the material table (0 for one material)
  std::vector<unsigned> flags;         // tms::flag bits
  std::vector<FieldValues> fields;     // user fields (empty unless the storage policy names some)

  std::size_t size() const { return position.size(); }

  // The user field `name`, or nullptr.
  const FieldValues* find_field(std::string_view name) const {
    for (const auto& f : fields)
      if (f.name == name) return &f;
    return nullptr;
  }
  // The values of user field `name` (made, zero-filled for every particle, if absent).
  std::vector<double>& field(std::string_view name, unsigned components = 1) {
    for (auto& f : fields)
      if (f.name == name) return f.values;
    fields.push_back({std::string(name), components, std::vector<double>(size() * components, 0.0)});
    return fields.back().values;
  }

  void add(const Vec3& x, double r, const Vec3& v = {}, const Vec3& w = {}, double T = 298.15,
           unsigned f = 0, int mat = 0) {
    complete();
    position.push_back(x);
    radius.push_back(r);
    velocity.push_back(v);
    angular_velocity.push_back(w);
    temperature.push_back(T);
    material.push_back(mat);
    flags.push_back(f);
  }

  // Fills the optional fields to size() with their defaults.
  void complete(double default_temperature = 298.15) {
    const std::size_t n = position.size();
    if (radius.size() < n) radius.resize(n, 0.0);
    if (velocity.size() < n) velocity.resize(n);
    if (angular_velocity.size() < n) angular_velocity.resize(n);
    if (temperature.size() < n) temperature.resize(n, default_temperature);
    if (material.size() < n) material.resize(n, 0);
    if (flags.size() < n) flags.resize(n, 0u);
  }
};

// The axis-aligned box [lower, upper] that holds the spheres (centres +- radii); for no particles, the
// box from (-1, -1, -1) to (1, 1, 1) m (where tms/io/wall_vtk.hpp draws infinite walls about nothing).
struct ParticleBox {
  Vec3 lower, upper;
};
inline ParticleBox bounding_box(const ParticleSet& p) {
  if (p.size() == 0) return {{-1, -1, -1}, {1, 1, 1}};
  ParticleBox b{{HUGE_VAL, HUGE_VAL, HUGE_VAL}, {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL}};
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = i < p.radius.size() ? p.radius[i] : 0.0;
    const Vec3 x = p.position[i];
    b.lower = {std::fmin(b.lower.x, x.x - r), std::fmin(b.lower.y, x.y - r), std::fmin(b.lower.z, x.z - r)};
    b.upper = {std::fmax(b.upper.x, x.x + r), std::fmax(b.upper.y, x.y + r), std::fmax(b.upper.z, x.z + r)};
  }
  return b;
}

}  // namespace tms
