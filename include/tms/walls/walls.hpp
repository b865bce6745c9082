// tms/walls/walls.hpp: walls as a policy of Simulation. tms::Walls<Shapes...> names the wall shapes a
// simulation may hold (compiled in); how many walls of each, where they are, how they move, their
// material and their thermal condition are run-time values, given as a tms::WallSet when the
// simulation is made:
//
//   using Sim = tms::Simulation<tms::OpenMP, tms::HertzMindlin, tms::Materials<2>,
//                               tms::Walls<tms::Plane, tms::CylinderWall>>;
//   Sim::wall_set_type walls;
//   walls.add(tms::Plane{.point = {0, 0, 0}, .normal = {0, 0, 1}}, tms::WallMotion::fixed(), /*material=*/1);
//   walls.add(tms::CylinderWall{.point = {0, 0, 0}, .axis = {0, 0, 1}, .radius = 1e-3}, {}, 1);
//   Sim sim(backend, particles, laws, {}, config, walls);
//   ... sim.walls().report(0).force ...
//
// Without a Walls policy (the default, tms::NoWalls) nothing of this is compiled into the step.
// A wall is the partner j of a contact with infinite radius and mass; its law parameters are the
// law table's entry for (the particle's material, the wall's material). docs/walls.md has the models.
#pragma once

#include <concepts>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "tms/core/detail/param_pack.hpp"
#include "tms/walls/cylinder.hpp"
#include "tms/walls/disc.hpp"
#include "tms/walls/motion.hpp"
#include "tms/walls/plane.hpp"
#include "tms/walls/rectangle.hpp"
#include "tms/walls/thermal.hpp"
#include "tms/walls/wall_geometry.hpp"

namespace tms {

namespace detail {
template <class X, class... T>
constexpr int count_of() {
  return (int(std::is_same_v<X, T>) + ... + 0);
}
}  // namespace detail

// One wall: a shape, how it moves, its material id (the law table's entry (particle material, this)
// gives the contact law's parameters) and its thermal condition.
template <WallGeometry G>
struct Wall {
  G shape;
  WallMotion motion{};
  int material = 0;
  WallThermal thermal{};
};

// The walls of one simulation, on the host, numbered in the order they were added (0, 1, ...): every
// report and setter takes that number. Kept by kind (one list per shape) for the kernels.
template <WallGeometry... G>
class WallSet {
 public:
  static constexpr int kinds = sizeof...(G);
  template <class S>
  static constexpr std::size_t kind_of = detail::index_of<S, G...>();

  // Adds a wall and returns its number. Directions are normalised; a value out of range throws
  // std::invalid_argument naming the wall, the key and the allowed range.
  template <class S>
  int add(S shape, const WallMotion& motion = {}, int material = 0, const WallThermal& thermal = {}) {
    static_assert(kind_of<S> < sizeof...(G), "tms::WallSet::add: this shape is not one of the WallSet's kinds (name it "
                                             "in tms::Walls<...> of the Simulation)");
    const std::string who = "tms::WallSet: wall " + std::to_string(size()) + " (" + S::name + ")";
    S::prepare(shape, who);
    double area = 0;
    if constexpr (FlatWallGeometry<S>) area = S::area(shape);
    detail::check_motion(motion, S::flat, area, who);
    detail::check_thermal(thermal, who);
    if (material < 0)
      throw std::invalid_argument(who + ": material = " + std::to_string(material) + " is out of range; allowed: >= 0 "
                                  "(and below the Simulation's number of materials)");
    auto& list = std::get<kind_of<S>>(walls_);
    order_.push_back({static_cast<int>(kind_of<S>), static_cast<int>(list.size())});
    list.push_back(Wall<S>{shape, motion, material, thermal});
    return static_cast<int>(order_.size()) - 1;
  }
  template <class S>
  int add(const Wall<S>& w) {
    return add(w.shape, w.motion, w.material, w.thermal);
  }

  std::size_t size() const { return order_.size(); }
  bool empty() const { return order_.empty(); }
  // The walls of one shape, in the order added.
  template <class S>
  const std::vector<Wall<S>>& of() const {
    return std::get<kind_of<S>>(walls_);
  }
  template <class S>
  std::vector<Wall<S>>& of() {
    return std::get<kind_of<S>>(walls_);
  }
  int kind(int w) const { return order_.at(static_cast<std::size_t>(w)).first; }
  int index_in_kind(int w) const { return order_.at(static_cast<std::size_t>(w)).second; }
  // The number of walls of kind k.
  int count(int k) const { return count_impl(k, std::index_sequence_for<G...>{}); }

  // f(wall) for wall w, whatever its shape (f takes any Wall<S>).
  template <class F>
  decltype(auto) visit(int w, F&& f) const {
    check(w);
    return visit_impl<0>(w, f);
  }
  template <class F>
  decltype(auto) visit(int w, F&& f) {
    check(w);
    return visit_impl<0>(w, f);
  }
  const char* name(int w) const {
    return visit(w, [](const auto& wall) -> const char* { return std::remove_cvref_t<decltype(wall.shape)>::name; });
  }

 private:
  void check(int w) const {
    if (w < 0 || static_cast<std::size_t>(w) >= order_.size())
      throw std::out_of_range("tms::WallSet: wall " + std::to_string(w) + " does not exist; allowed: 0 to " +
                              std::to_string(static_cast<long>(order_.size()) - 1));
  }
  template <std::size_t... K>
  int count_impl(int k, std::index_sequence<K...>) const {
    int c = 0;
    ((c = (static_cast<int>(K) == k ? static_cast<int>(std::get<K>(walls_).size()) : c)), ...);
    return c;
  }
  template <std::size_t K, class Self, class F>
  static decltype(auto) visit_in(Self& self, int w, F& f) {
    if constexpr (K + 1 < sizeof...(G)) {
      if (self.order_[static_cast<std::size_t>(w)].first != static_cast<int>(K)) return visit_in<K + 1>(self, w, f);
    }
    return f(std::get<K>(self.walls_)[static_cast<std::size_t>(self.order_[static_cast<std::size_t>(w)].second)]);
  }
  template <std::size_t K, class F>
  decltype(auto) visit_impl(int w, F& f) const {
    return visit_in<K>(*this, w, f);
  }
  template <std::size_t K, class F>
  decltype(auto) visit_impl(int w, F& f) {
    return visit_in<K>(*this, w, f);
  }

  std::tuple<std::vector<Wall<G>>...> walls_;
  std::vector<std::pair<int, int>> order_;  // (kind, index in its kind) of each wall
};

// The walls policy: the shapes a simulation's walls may have. Each shape once.
template <WallGeometry... G>
struct Walls {
  static_assert(sizeof...(G) >= 1, "tms::Walls<...>: name at least one wall shape (tms::Plane, tms::Disc, "
                                   "tms::Rectangle, tms::CylinderWall or one's own tms::WallGeometry)");
  static_assert(((detail::count_of<G, G...>() == 1) && ...), "tms::Walls<...>: a wall shape is named twice (a set "
                                                              "holds any number of walls of each shape)");
  static constexpr int kind_count = sizeof...(G);
  static constexpr bool enabled = true;
  using set_type = WallSet<G...>;
};

// No walls (the default): nothing of the walls is compiled into the step.
struct NoWalls {
  static constexpr int kind_count = 0;
  static constexpr bool enabled = false;
  using set_type = WallSet<>;
};

template <class W>
concept WallsPolicy = requires {
  { W::kind_count } -> std::convertible_to<int>;
  { W::enabled } -> std::convertible_to<bool>;
  typename W::set_type;
};

}  // namespace tms
