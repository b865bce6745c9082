// tms/core/fields.hpp: the particle fields, each a tag type (Cabana's field tags), and the one list of
// them that storage, views, the host ParticleSet, checkpoints, particle CSV and VTU are made from.
//
// A field tag names its value type, its name (the ParticleSet key, the checkpoint record, the CSV
// column(s), the VTU array), its unit and its role:
//
//   struct GrainSize {
//     using value_type = double;                          // double, float, int, unsigned or Vec3
//     static constexpr const char* name = "grain_size";
//     static constexpr const char* unit = "m";
//     static constexpr tms::FieldRole role = tms::FieldRole::state;
//     static constexpr double default_value = 1e-6;       // optional (else 0): where a ParticleSet lacks it
//   };
//
// A user field is added by naming it in the storage policy, tms::SoA<GrainSize> (tms/core/storage.hpp):
// it is then stored on the backend, uploaded from and downloaded to ParticleSet::fields, written to
// checkpoints, particle CSV files (column grain_size; x/y/z suffixes for a Vec3) and VTU snapshots,
// and read by any law or pair heat mechanism that names it (`using pair_fields = tms::FieldList<F>;`,
// tms/contact/geometry.hpp: ContactGeometryWith). Nothing in the core changes. The core fields below are the same kind of tag; the library's code names them as members
// (p.position[i]), which `of(...)` maps to.
#pragma once

#include <concepts>
#include <cstddef>
#include <type_traits>

#include "tms/config.hpp"
#include "tms/core/vec3.hpp"

namespace tms {

enum class FieldRole : unsigned char {
  state,    // what a particle is: given in the ParticleSet, checkpointed, downloaded
  derived,  // computed on the backend from the state (masses, conductivity): not given, not checkpointed
  output,   // written by each step for observers (force, torque, heat flow): not given, not checkpointed
};

template <class T>
inline constexpr bool is_field_value_v = std::is_same_v<T, double> || std::is_same_v<T, float> ||
                                         std::is_same_v<T, int> || std::is_same_v<T, unsigned> ||
                                         std::is_same_v<T, Vec3>;

// What a field tag must provide.
template <class F>
concept ParticleField = requires {
  typename F::value_type;
  { F::name } -> std::convertible_to<const char*>;
  { F::unit } -> std::convertible_to<const char*>;
  { F::role } -> std::convertible_to<FieldRole>;
} && is_field_value_v<typename F::value_type>;

// Components of a value: 3 for Vec3, 1 otherwise.
template <class T>
inline constexpr unsigned components_v = std::is_same_v<T, Vec3> ? 3u : 1u;

// The default of a field where a ParticleSet does not give it.
template <class F>
constexpr double field_default() {
  if constexpr (requires { F::default_value; }) return static_cast<double>(F::default_value);
  else return 0.0;
}

// A field that the library names as a member of ParticleSet, ParticleArrays and the views (of(x) is
// that member); a user field is reached by tag only.
template <class F>
concept CoreField = ParticleField<F> && requires { F::core; };

template <class... F>
struct FieldList {
  static constexpr std::size_t size = sizeof...(F);
};

template <class... Lists>
struct concat_fields;
template <>
struct concat_fields<> {
  using type = FieldList<>;
};
template <class... A>
struct concat_fields<FieldList<A...>> {
  using type = FieldList<A...>;
};
template <class... A, class... B, class... Rest>
struct concat_fields<FieldList<A...>, FieldList<B...>, Rest...> {
  using type = typename concat_fields<FieldList<A..., B...>, Rest...>::type;
};
template <class... Lists>
using concat_fields_t = typename concat_fields<Lists...>::type;

template <class X, class List>
inline constexpr bool field_in_v = false;
template <class X, class... F>
inline constexpr bool field_in_v<X, FieldList<F...>> = (std::is_same_v<X, F> || ...);

// Calls f(Field{}) for every field of the list, in order.
template <class... F, class Fn>
constexpr void for_each_field(FieldList<F...>, Fn&& f) {
  (f(F{}), ...);
}

// The core fields (vtu: written to VTU snapshots as a data array; the position is the points, the flags
// are written bit by bit, tms/io/vtk.hpp).
namespace field {
template <class T, FieldRole R, bool Vtu>
struct core_field {
  using value_type = T;
  static constexpr FieldRole role = R;
  static constexpr bool vtu = Vtu;
  static constexpr bool core = true;
};
// x (the VTU points)
struct Position : core_field<Vec3, FieldRole::state, false> {
  static constexpr const char* name = "position";
  static constexpr const char* unit = "m";
  template <class A>
  TMS_HD TMS_INLINE static constexpr auto& of(A& a) { return a.position; }
};
// R
struct Radius : core_field<double, FieldRole::state, true> {
  static constexpr const char* name = "radius";
  static constexpr const char* unit = "m";
  template <class A>
  TMS_HD TMS_INLINE static constexpr auto& of(A& a) { return a.radius; }
};
// v
struct Velocity : core_field<Vec3, FieldRole::state, true> {
  static constexpr const char* name = "velocity";
  static constexpr const char* unit = "m/s";
  template <class A>
  TMS_HD TMS_INLINE static constexpr auto& of(A& a) { return a.velocity; }
};
// w
struct AngularVelocity : core_field<Vec3, FieldRole::state, false> {
  static constexpr const char* name = "angular_velocity";
  static constexpr const char* unit = "rad/s";
  template <class A>
  TMS_HD TMS_INLINE static constexpr auto& of(A& a) { return a.angular_velocity; }
};
// T
struct Temperature : core_field<double, FieldRole::state, true> {
  static constexpr const char* name = "temperature";
  static constexpr const char* unit = "K";
  template <class A>
  TMS_HD TMS_INLINE static constexpr auto& of(A& a) { return a.temperature; }
};
// tms::flag bits
struct Flags : core_field<unsigned, FieldRole::state, true> {
  static constexpr const char* name = "flags";
  static constexpr const char* unit = "";
  template <class A>
  TMS_HD TMS_INLINE static constexpr auto& of(A& a) { return a.flags; }
};
// material id (tms/core/materials.hpp)
struct Material : core_field<int, FieldRole::state, false> {
  static constexpr const char* name = "material";
  static constexpr const char* unit = "";
  template <class A>
  TMS_HD TMS_INLINE static constexpr auto& of(A& a) { return a.material; }
};
// mechanical mass S_m rho V (MODEL.md 1)
struct Mass : core_field<double, FieldRole::derived, false> {
  static constexpr const char* name = "mass";
  static constexpr const char* unit = "kg";
  template <class A>
  TMS_HD TMS_INLINE static constexpr auto& of(A& a) { return a.mass; }
};
// real mass rho V (MODEL.md 1)
struct ThermalMass : core_field<double, FieldRole::derived, false> {
  static constexpr const char* name = "thermal_mass";
  static constexpr const char* unit = "kg";
  template <class A>
  TMS_HD TMS_INLINE static constexpr auto& of(A& a) { return a.thermal_mass; }
};
// kappa(T), refreshed after each temperature update
struct Conductivity : core_field<double, FieldRole::derived, false> {
  static constexpr const char* name = "conductivity";
  static constexpr const char* unit = "W/(m K)";
  template <class A>
  TMS_HD TMS_INLINE static constexpr auto& of(A& a) { return a.conductivity; }
};
// total force of the last step
struct Force : core_field<Vec3, FieldRole::output, false> {
  static constexpr const char* name = "force";
  static constexpr const char* unit = "N";
  template <class A>
  TMS_HD TMS_INLINE static constexpr auto& of(A& a) { return a.force; }
};
// total torque of the last step
struct Torque : core_field<Vec3, FieldRole::output, false> {
  static constexpr const char* name = "torque";
  static constexpr const char* unit = "N m";
  template <class A>
  TMS_HD TMS_INLINE static constexpr auto& of(A& a) { return a.torque; }
};
// total heat flow into the particle of the last step
struct HeatFlow : core_field<double, FieldRole::output, false> {
  static constexpr const char* name = "heat_flow";
  static constexpr const char* unit = "W";
  template <class A>
  TMS_HD TMS_INLINE static constexpr auto& of(A& a) { return a.heat_flow; }
};
}  // namespace field

// Every core field, state first, in the order of checkpoints and particle CSV files.
using CoreStateFields = FieldList<field::Position, field::Radius, field::Velocity, field::AngularVelocity,
                                  field::Temperature, field::Flags, field::Material>;
using CoreFields = concat_fields_t<CoreStateFields, FieldList<field::Mass, field::ThermalMass, field::Conductivity,
                                                              field::Force, field::Torque, field::HeatFlow>>;

// The particle CSV column names of a field: x/y/z for the position, vx.. for the velocity, wx.. for the
// spin, name_x/name_y/name_z for other vectors, the name for scalars.
template <class F>
constexpr const char* csv_column(unsigned component) {
  if constexpr (std::is_same_v<F, field::Position>) return component == 0 ? "x" : component == 1 ? "y" : "z";
  else if constexpr (std::is_same_v<F, field::Velocity>) return component == 0 ? "vx" : component == 1 ? "vy" : "vz";
  else if constexpr (std::is_same_v<F, field::AngularVelocity>) return component == 0 ? "wx" : component == 1 ? "wy" : "wz";
  else return nullptr;  // the name (and _x/_y/_z for vectors): built by the caller
}

}  // namespace tms
