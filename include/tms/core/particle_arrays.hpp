// tms/core/particle_arrays.hpp: particle storage on a backend, structure of arrays in double
// precision (a sintering step moves a particle ~1e-12 m in a 1e-5 m sample: float cannot resolve it).
//
// ParticleArrays<B> owns the arrays; ParticleView is a bundle of raw pointers that kernels capture by
// value, and ConstParticleView its read-only twin (what a const ParticleArrays gives, for observers). A
// view is invalidated by any resize of the arrays it was taken from (as Cabana's slices are).
#pragma once

#include <cstddef>
#include <numbers>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "tms/concepts.hpp"
#include "tms/config.hpp"
#include "tms/core/particles.hpp"
#include "tms/core/vec3.hpp"

namespace tms {

// Non-owning view of the particle fields, for kernels: BasicParticleView<false> writes them,
// BasicParticleView<true> only reads them. Functions that only read particles take a ConstParticleView,
// to which a ParticleView converts.
template <bool Const>
struct BasicParticleView {
  template <class T>
  using field = std::conditional_t<Const, const T, T>;

  field<Vec3>* position;          // x [m]
  field<Vec3>* velocity;          // v [m/s]
  field<Vec3>* angular_velocity;  // w [rad/s]
  field<Vec3>* force;             // total force of the last step [N]
  field<Vec3>* torque;            // total torque of the last step [N m]
  field<double>* radius;          // R [m]
  field<double>* mass;            // mechanical mass S_m * rho * V [kg] (MODEL.md 1)
  field<double>* thermal_mass;    // real mass rho * V [kg] (MODEL.md 1)
  field<double>* temperature;     // T [K]
  field<double>* heat_flow;       // total heat flow into the particle of the last step [W]
  field<double>* conductivity;    // kappa(T) [W/(m K)], refreshed after each temperature update
  field<int>* material;           // material index
  field<unsigned>* flags;         // tms::flag bits
  std::size_t size;

  // The same fields, read-only (kernels pass their ParticleView to a function that takes a
  // ConstParticleView). A template so that ConstParticleView declares no conversion to itself, which
  // nvcc and clang warn about.
  template <bool ToConst>
    requires(ToConst && !Const)
  TMS_HD TMS_INLINE operator BasicParticleView<ToConst>() const {
    return {position,    velocity,  angular_velocity, force,    torque, radius, mass, thermal_mass,
            temperature, heat_flow, conductivity,     material, flags,  size};
  }
};
using ParticleView = BasicParticleView<false>;
using ConstParticleView = BasicParticleView<true>;

template <Backend B>
struct ParticleArrays {
  template <class T>
  using vec = typename B::template vector<T>;

  vec<Vec3> position, velocity, angular_velocity, force, torque;
  vec<double> radius, mass, thermal_mass, temperature, heat_flow, conductivity;
  vec<int> material;
  vec<unsigned> flags;

  std::size_t size() const { return position.size(); }
  std::size_t memory_bytes() const {
    return allocated_bytes(position, velocity, angular_velocity, force, torque, radius, mass, thermal_mass, temperature,
                           heat_flow, conductivity, material, flags);
  }

  ParticleView view() { return make_view<ParticleView>(*this); }
  ConstParticleView view() const { return make_view<ConstParticleView>(*this); }

  // Uploads a host ParticleSet. Masses from the true density and the mechanical mass scale S_m.
  void assign(const B& backend, ParticleSet p, double density, double mass_scale) {
    p.complete();
    const std::size_t n = p.size();
    std::vector<double> m(n), mt(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double r = p.radius[i];
      if (!(r > 0.0))
        throw std::invalid_argument("tms: particle " + std::to_string(i) + " has radius " + std::to_string(r) +
                                    " m; radii must be > 0");
      mt[i] = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
      m[i] = mass_scale * mt[i];
    }
    from_host(backend, p.position, position);
    from_host(backend, p.velocity, velocity);
    from_host(backend, p.angular_velocity, angular_velocity);
    from_host(backend, std::vector<Vec3>(n), force);
    from_host(backend, std::vector<Vec3>(n), torque);
    from_host(backend, p.radius, radius);
    from_host(backend, m, mass);
    from_host(backend, mt, thermal_mass);
    from_host(backend, p.temperature, temperature);
    from_host(backend, std::vector<double>(n, 0.0), heat_flow);
    from_host(backend, std::vector<double>(n, 0.0), conductivity);
    from_host(backend, p.material, material);
    from_host(backend, p.flags, flags);
  }

  // Only position, radius, temperature and flags (velocities, spins and materials left empty): what
  // the observables need, at half the transfer of download().
  ParticleSet download_geometry(const B& backend) const {
    ParticleSet p;
    p.position = to_host(backend, position);
    p.radius = to_host(backend, radius);
    p.temperature = to_host(backend, temperature);
    p.flags = to_host(backend, flags);
    return p;
  }

  ParticleSet download(const B& backend) const {
    ParticleSet p = download_geometry(backend);
    p.velocity = to_host(backend, velocity);
    p.angular_velocity = to_host(backend, angular_velocity);
    p.material = to_host(backend, material);
    return p;
  }

 private:
  // Both views from one list of fields (a is *this, const or not).
  template <class View, class Arrays>
  static View make_view(Arrays& a) {
    return {raw(a.position),     raw(a.velocity),    raw(a.angular_velocity), raw(a.force),
            raw(a.torque),       raw(a.radius),      raw(a.mass),             raw(a.thermal_mass),
            raw(a.temperature),  raw(a.heat_flow),   raw(a.conductivity),     raw(a.material),
            raw(a.flags),        a.size()};
  }
};

}  // namespace tms
