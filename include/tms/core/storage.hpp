// tms/core/storage.hpp: particle storage policies. A storage policy says which fields a Simulation's
// particles carry besides the core ones (user fields, tms/core/fields.hpp) and in what type each is
// kept on the backend. Two are provided:
//
//   tms::SoA<Extra...>              every field in its own array, in its own type (the default, SoA<>)
//   tms::SoAFloatOutputs<Extra...>  the same, with the step's outputs (force, torque, heat flow: written
//                                   every step, read by no step) kept in single precision: the
//                                   trajectories are the same bits, the outputs round to float
//
// A policy is a struct with `name`, `extra_fields` (a FieldList) and `template <class F> using
// stored_type` (the type field F is kept in; a different type must convert both ways, as float and
// Vec3f do). Kernels see every field through a view (tms/core/particle_arrays.hpp): a plain pointer
// where the stored type is the value type, a converting pointer otherwise.
#pragma once

#include <concepts>
#include <cstddef>
#include <type_traits>
#include <vector>

#include "tms/config.hpp"
#include "tms/core/fields.hpp"
#include "tms/core/vec3.hpp"

namespace tms {

template <class... Extra>
struct SoA {
  static constexpr const char* name = "soa";
  using extra_fields = FieldList<Extra...>;
  template <class F>
  using stored_type = typename F::value_type;
};

// The single-precision type of a value type (Vec3 -> Vec3f, double -> float; others unchanged).
template <class T>
using single_precision_t = std::conditional_t<std::is_same_v<T, Vec3>, Vec3f, std::conditional_t<std::is_same_v<T, double>, float, T>>;

template <class... Extra>
struct SoAFloatOutputs {
  static constexpr const char* name = "soa-float-outputs";
  using extra_fields = FieldList<Extra...>;
  template <class F>
  using stored_type = std::conditional_t<F::role == FieldRole::output, single_precision_t<typename F::value_type>,
                                         typename F::value_type>;
};

namespace detail {
template <class... F>
constexpr bool unique_user_fields(FieldList<F...>) {
  return ((!CoreField<F>) && ...) && ((ParticleField<F>) && ...);
}
}  // namespace detail

template <class S>
concept ParticleStorage = requires {
  { S::name } -> std::convertible_to<const char*>;
  typename S::extra_fields;
  typename S::template stored_type<field::Position>;
} && detail::unique_user_fields(typename S::extra_fields{});

// ---- conversions between a field's value type and its stored type ------------------------------
template <class S, class T>
TMS_HD TMS_INLINE S store_as(const T& v) {
  if constexpr (std::is_same_v<S, T>) return v;
  else return static_cast<S>(v);
}
template <class T, class S>
TMS_HD TMS_INLINE T load_as(const S& s) {
  if constexpr (std::is_same_v<S, T>) return s;
  else return static_cast<T>(s);
}

// A pointer to a field kept as S and seen as T: p[i] reads a T and takes a T (converting each way).
template <class T, class S>
struct ConvertingPointer {
  S* data;
  struct Reference {
    S* at;
    TMS_HD TMS_INLINE operator T() const { return load_as<T>(*at); }
    TMS_HD TMS_INLINE const Reference& operator=(const T& v) const {
      *at = store_as<S>(v);
      return *this;
    }
  };
  TMS_HD TMS_INLINE Reference operator[](std::size_t i) const { return {data + i}; }
};
template <class T, class S>
struct ConvertingPointer<const T, S> {
  const S* data;
  TMS_HD TMS_INLINE T operator[](std::size_t i) const { return load_as<T>(data[i]); }
};

// What a view holds for field F of storage Storage: T* (const T* when Const) where the field is kept in
// its own type, a ConvertingPointer otherwise.
template <bool Const, class F, class Storage>
using field_pointer_t = std::conditional_t<
    std::is_same_v<typename Storage::template stored_type<F>, typename F::value_type>,
    std::conditional_t<Const, const typename F::value_type*, typename F::value_type*>,
    ConvertingPointer<std::conditional_t<Const, const typename F::value_type, typename F::value_type>,
                      std::conditional_t<Const, const typename Storage::template stored_type<F>,
                                         typename Storage::template stored_type<F>>>>;

// Host vectors between value and stored types.
template <class S, class T>
std::vector<S> to_stored(const std::vector<T>& v) {
  if constexpr (std::is_same_v<S, T>) {
    return v;
  } else {
    std::vector<S> out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) out[i] = store_as<S>(v[i]);
    return out;
  }
}
template <class T, class S>
std::vector<T> from_stored(const std::vector<S>& v) {
  if constexpr (std::is_same_v<S, T>) {
    return v;
  } else {
    std::vector<T> out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) out[i] = load_as<T>(v[i]);
    return out;
  }
}

namespace detail {
// One slot per field of a list (Slot<F> for each F), with access by tag: the user fields' arrays in
// ParticleArrays and their pointers in the views.
template <template <class> class Slot, class... F>
struct FieldTuple {};
template <template <class> class Slot, class H, class... T>
struct FieldTuple<Slot, H, T...> {
  Slot<H> head{};
  FieldTuple<Slot, T...> tail{};
};
template <class X, template <class> class Slot, class H, class... T>
TMS_HD TMS_INLINE constexpr auto& tuple_get(FieldTuple<Slot, H, T...>& t) {
  if constexpr (std::is_same_v<X, H>) return t.head;
  else return tuple_get<X>(t.tail);
}
template <class X, template <class> class Slot, class H, class... T>
TMS_HD TMS_INLINE constexpr const auto& tuple_get(const FieldTuple<Slot, H, T...>& t) {
  if constexpr (std::is_same_v<X, H>) return t.head;
  else return tuple_get<X>(t.tail);
}
template <template <class> class Slot, class List>
struct field_tuple_of;
template <template <class> class Slot, class... F>
struct field_tuple_of<Slot, FieldList<F...>> {
  using type = FieldTuple<Slot, F...>;
};
}  // namespace detail

}  // namespace tms
