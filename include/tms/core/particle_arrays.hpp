// tms/core/particle_arrays.hpp: particle storage on a backend, one array per field of the storage
// policy (tms/core/storage.hpp), in double precision unless the policy says otherwise (a sintering
// step moves a particle ~1e-12 m in a 1e-5 m sample: float cannot resolve positions).
//
// ParticleArrays<B, Storage> owns the arrays; BasicParticleView<Const, Storage> is a bundle of
// pointers that kernels capture by value: ParticleView writes the fields, ConstParticleView only reads
// them (what a const ParticleArrays gives, for observers). The core fields are members of both
// (p.position[i]); every field, a user field too, is reached by its tag: p.get<GrainSize>()[i]. A view
// is invalidated by any resize of the arrays it was taken from (as Cabana's slices are).
#pragma once

#include <cmath>
#include <cstddef>
#include <numbers>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "tms/concepts.hpp"
#include "tms/config.hpp"
#include "tms/core/fields.hpp"
#include "tms/core/particles.hpp"
#include "tms/core/storage.hpp"
#include "tms/core/vec3.hpp"

namespace tms {

namespace detail {
template <bool Const, class Storage>
struct view_slots {
  template <class F>
  using slot = field_pointer_t<Const, F, Storage>;
};
template <bool Const, class Storage>
using view_extras_t = typename field_tuple_of<view_slots<Const, Storage>::template slot, typename Storage::extra_fields>::type;
}  // namespace detail

// Non-owning view of the particle fields, for kernels. The user fields' pointers are its base (empty,
// so taking no room, without user fields).
template <bool Const, class Storage = SoA<>>
struct BasicParticleView : detail::view_extras_t<Const, Storage> {
  using storage_type = Storage;
  template <class F>
  using pointer = field_pointer_t<Const, F, Storage>;

  pointer<field::Position> position;                 // x [m]
  pointer<field::Velocity> velocity;                 // v [m/s]
  pointer<field::AngularVelocity> angular_velocity;  // w [rad/s]
  pointer<field::Force> force;                       // total force of the last step [N]
  pointer<field::Torque> torque;                     // total torque of the last step [N m]
  pointer<field::Radius> radius;                     // R [m]
  pointer<field::Mass> mass;                         // mechanical mass S_m * rho * V [kg] (MODEL.md 1)
  pointer<field::ThermalMass> thermal_mass;          // real mass rho * V [kg] (MODEL.md 1)
  pointer<field::Temperature> temperature;           // T [K]
  pointer<field::HeatFlow> heat_flow;                // total heat flow into the particle of the last step [W]
  pointer<field::Conductivity> conductivity;         // kappa(T) [W/(m K)], refreshed after each temperature update
  pointer<field::Material> material;                 // material index
  pointer<field::Flags> flags;                       // tms::flag bits
  std::size_t size;

  // Field F's pointer, by tag (a core field's member, or a user field's).
  template <class F>
  TMS_HD TMS_INLINE pointer<F> get() const {
    if constexpr (CoreField<F>) return F::of(*this);
    else return detail::tuple_get<F>(static_cast<const detail::view_extras_t<Const, Storage>&>(*this));
  }
  template <class F>
  TMS_HD TMS_INLINE pointer<F>& get_ref() {
    if constexpr (CoreField<F>) return F::of(*this);
    else return detail::tuple_get<F>(static_cast<detail::view_extras_t<Const, Storage>&>(*this));
  }

  // The same fields, read-only (kernels pass their ParticleView to a function that takes a
  // ConstParticleView). A template so that ConstParticleView declares no conversion to itself, which
  // nvcc and clang warn about.
  template <bool ToConst>
    requires(ToConst && !Const)
  TMS_HD TMS_INLINE operator BasicParticleView<ToConst, Storage>() const {
    BasicParticleView<ToConst, Storage> v;
    copy_to(v, concat_fields_t<CoreFields, typename Storage::extra_fields>{});
    v.size = size;
    return v;
  }

 private:
  template <class To, class... F>
  TMS_HD TMS_INLINE void copy_to(To& v, FieldList<F...>) const {
    ((v.template get_ref<F>() = to_const(get<F>())), ...);
  }
  template <class T>
  TMS_HD TMS_INLINE static const T* to_const(T* p) {
    return p;
  }
  template <class T, class S>
  TMS_HD TMS_INLINE static ConvertingPointer<const T, const S> to_const(const ConvertingPointer<T, S>& p) {
    return {p.data};
  }
};
using ParticleView = BasicParticleView<false>;
using ConstParticleView = BasicParticleView<true>;

template <Backend B, class Storage = SoA<>>
struct ParticleArrays {
  static_assert(ParticleStorage<Storage>, "a particle storage policy must provide name, extra_fields (a FieldList of "
                                          "user field tags, none a core field) and stored_type<F> (tms/core/storage.hpp)");
  using storage_type = Storage;
  using extra_fields = typename Storage::extra_fields;
  using fields = concat_fields_t<CoreFields, extra_fields>;
  template <class F>
  using vector_of = typename B::template vector<typename Storage::template stored_type<F>>;
  using view_type = BasicParticleView<false, Storage>;
  using const_view_type = BasicParticleView<true, Storage>;

  vector_of<field::Position> position;
  vector_of<field::Velocity> velocity;
  vector_of<field::AngularVelocity> angular_velocity;
  vector_of<field::Force> force;
  vector_of<field::Torque> torque;
  vector_of<field::Radius> radius;
  vector_of<field::Mass> mass;
  vector_of<field::ThermalMass> thermal_mass;
  vector_of<field::Temperature> temperature;
  vector_of<field::HeatFlow> heat_flow;
  vector_of<field::Conductivity> conductivity;
  vector_of<field::Material> material;
  vector_of<field::Flags> flags;
  typename detail::field_tuple_of<vector_of, extra_fields>::type extras;

  // Field F's array, by tag.
  template <class F>
  auto& get() {
    if constexpr (CoreField<F>) return F::of(*this);
    else return detail::tuple_get<F>(extras);
  }
  template <class F>
  const auto& get() const {
    if constexpr (CoreField<F>) return F::of(*this);
    else return detail::tuple_get<F>(extras);
  }

  std::size_t size() const { return position.size(); }
  std::size_t memory_bytes() const { return memory_bytes_of(fields{}); }

  view_type view() { return make_view<view_type>(*this, fields{}); }
  const_view_type view() const { return make_view<const_view_type>(*this, fields{}); }

  // Uploads a host ParticleSet. Masses from the true density and the mechanical mass scale S_m.
  void assign(const B& backend, ParticleSet p, double density, double mass_scale) {
    assign(backend, std::move(p), std::vector<double>{density}, mass_scale);
  }
  // The same with a density per material (material m: densities[m]; one entry: every material).
  void assign(const B& backend, ParticleSet p, const std::vector<double>& densities, double mass_scale) {
    p.complete();
    const std::size_t n = p.size();
    std::vector<double> m(n), mt(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double r = p.radius[i];
      if (!(r > 0.0))
        throw std::invalid_argument("tms: particle " + std::to_string(i) + " has radius " + std::to_string(r) +
                                    " m; radii must be > 0");
      const int mat = p.material[i];
      if (mat < 0 || (densities.size() > 1 && static_cast<std::size_t>(mat) >= densities.size()))
        throw std::invalid_argument("tms: particle " + std::to_string(i) + " has material " + std::to_string(mat) +
                                    "; allowed: 0 to " + std::to_string(densities.size() > 1 ? densities.size() - 1 : 0) +
                                    " (one density per material)");
      const double density = densities.size() > 1 ? densities[static_cast<std::size_t>(mat)] : densities.at(0);
      mt[i] = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
      m[i] = mass_scale * mt[i];
    }
    for_each_field(CoreStateFields{}, [&](auto f) { upload<decltype(f)>(backend, F_of<decltype(f)>(p)); });
    upload<field::Mass>(backend, m);
    upload<field::ThermalMass>(backend, mt);
    upload<field::Conductivity>(backend, std::vector<double>(n, 0.0));
    upload<field::Force>(backend, std::vector<Vec3>(n));
    upload<field::Torque>(backend, std::vector<Vec3>(n));
    upload<field::HeatFlow>(backend, std::vector<double>(n, 0.0));
    for_each_field(extra_fields{}, [&](auto f) { upload<decltype(f)>(backend, user_values<decltype(f)>(p)); });
  }

  // Only position, radius, temperature and flags (velocities, spins, materials and user fields left
  // empty): what the observables need, at half the transfer of download().
  ParticleSet download_geometry(const B& backend) const {
    ParticleSet p;
    p.position = download<field::Position>(backend);
    p.radius = download<field::Radius>(backend);
    p.temperature = download<field::Temperature>(backend);
    p.flags = download<field::Flags>(backend);
    return p;
  }

  // Every state field, the user fields included.
  ParticleSet download(const B& backend) const {
    ParticleSet p;
    for_each_field(CoreStateFields{}, [&](auto f) { F_of<decltype(f)>(p) = download<decltype(f)>(backend); });
    for_each_field(extra_fields{}, [&](auto f) {
      using F = decltype(f);
      using T = typename F::value_type;
      constexpr unsigned c = components_v<T>;
      const std::vector<T> v = download<F>(backend);
      FieldValues out{F::name, c, std::vector<double>(v.size() * c)};
      for (std::size_t i = 0; i < v.size(); ++i) {
        if constexpr (c == 3) {
          out.values[3 * i] = v[i].x, out.values[3 * i + 1] = v[i].y, out.values[3 * i + 2] = v[i].z;
        } else {
          out.values[i] = static_cast<double>(v[i]);
        }
      }
      p.fields.push_back(std::move(out));
    });
    return p;
  }

  // Field F on the host, in its value type.
  template <class F>
  std::vector<typename F::value_type> download(const B& backend) const {
    return from_stored<typename F::value_type>(to_host(backend, get<F>()));
  }
  // Sets field F from host values.
  template <class F>
  void upload(const B& backend, const std::vector<typename F::value_type>& values) {
    from_host(backend, to_stored<typename Storage::template stored_type<F>>(values), get<F>());
  }

 private:
  template <class F>
  static auto& F_of(ParticleSet& p) {
    return F::of(p);
  }
  // A user field's values from the ParticleSet (its default where the set does not give it).
  template <class F>
  static std::vector<typename F::value_type> user_values(const ParticleSet& p) {
    using T = typename F::value_type;
    constexpr unsigned c = components_v<T>;
    const std::size_t n = p.size();
    std::vector<T> out(n);
    const FieldValues* given = p.find_field(F::name);
    if (given == nullptr) {
      const double d = field_default<F>();
      for (auto& x : out) {
        if constexpr (c == 3) x = Vec3{d, d, d};
        else x = static_cast<T>(d);
      }
      return out;
    }
    if (given->components != c || given->values.size() != n * c)
      throw std::invalid_argument(std::string("tms: ParticleSet field '") + F::name + "' holds " +
                                  std::to_string(given->values.size()) + " values of " + std::to_string(given->components) +
                                  " component(s); expected " + std::to_string(n * c) + " (" + std::to_string(c) +
                                  " per particle for " + std::to_string(n) + " particles)");
    for (std::size_t i = 0; i < n; ++i) {
      if constexpr (c == 3) {
        out[i] = Vec3{given->values[3 * i], given->values[3 * i + 1], given->values[3 * i + 2]};
      } else {
        const double d = given->values[i];
        out[i] = static_cast<T>(d);
        if (!std::is_floating_point_v<T> && !(static_cast<double>(out[i]) == d))
          throw std::invalid_argument(std::string("tms: ParticleSet field '") + F::name + "' of particle " +
                                      std::to_string(i) + " is " + std::to_string(d) + "; allowed: an integer of its type");
      }
    }
    return out;
  }
  template <class... F>
  std::size_t memory_bytes_of(FieldList<F...>) const {
    return (allocated_bytes(get<F>()) + ... + std::size_t{0});
  }
  // Both views from the one list of fields (a is *this, const or not).
  template <class View, class Arrays, class... F>
  static View make_view(Arrays& a, FieldList<F...>) {
    View v;
    ((v.template get_ref<F>() = pointer_of<View, F>(a.template get<F>())), ...);
    v.size = a.size();
    return v;
  }
  template <class View, class F, class Vector>
  static typename View::template pointer<F> pointer_of(Vector& vec) {
    using P = typename View::template pointer<F>;
    if constexpr (std::is_pointer_v<P>) return raw(vec);
    else return P{raw(vec)};
  }
};

}  // namespace tms
