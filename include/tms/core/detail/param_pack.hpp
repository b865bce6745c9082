// tms/core/detail/param_pack.hpp: a trivially copyable tuple of parameter structs, indexed at compile
// time (std::tuple is not trivially copyable, and kernels copy their captures bitwise). Used by the
// heat model (one Params per mechanism) and by per-material properties (one Params per material).
#pragma once

#include <cstddef>
#include <type_traits>

#include "tms/config.hpp"

namespace tms::detail {

template <class... T>
struct ParamPack {};
template <class H, class... T>
struct ParamPack<H, T...> {
  H head{};
  ParamPack<T...> tail{};
};

template <std::size_t I, class H, class... T>
TMS_HD TMS_INLINE constexpr const auto& pack_get(const ParamPack<H, T...>& p) {
  if constexpr (I == 0) return p.head;
  else return pack_get<I - 1>(p.tail);
}
template <std::size_t I, class H, class... T>
TMS_HD TMS_INLINE constexpr auto& pack_get(ParamPack<H, T...>& p) {
  if constexpr (I == 0) return p.head;
  else return pack_get<I - 1>(p.tail);
}

// The position of X in T... (sizeof...(T) if absent).
template <class X, class... T>
constexpr std::size_t index_of() {
  std::size_t i = 0, found = sizeof...(T);
  ((std::is_same_v<X, T> ? (found = (found == sizeof...(T) ? i : found), ++i) : ++i), ...);
  return found;
}

}  // namespace tms::detail
