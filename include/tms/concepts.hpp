// tms/concepts.hpp: what each policy of a Simulation must provide. Simulation<...> checks its
// arguments against these and rejects a bad policy with one sentence (see the static_asserts in
// tms/core/simulation.hpp). Each concept is testable alone: static_assert(!ContactLaw<Broken>).
#pragma once

#include <concepts>
#include <cstddef>
#include <type_traits>
#include <vector>

#include "tms/config.hpp"
#include "tms/contact/geometry.hpp"

namespace tms {

// ---- contact laws --------------------------------------------------------------------------
// A contact law is a struct with a nested aggregate Params (SI constants, precomputed on the host), a
// nested trivially copyable State (per-contact history that survives neighbour-list rebuilds), and
//   static ContactForce eval(const Params&, const ContactGeometry&, State&);   // per step
//   static State initial_state(const Params&, const ContactGeometry&, bool at_start);
// where at_start is true for contacts present when the simulation starts (the green body).
template <class L>
concept ContactLaw = requires { typename L::Params; typename L::State; } &&
    std::is_trivially_copyable_v<typename L::State> && std::is_default_constructible_v<typename L::State> &&
    requires(const typename L::Params& p, const ContactGeometry& g, typename L::State& s) {
      { L::eval(p, g, s) } -> std::same_as<ContactForce>;
      { L::initial_state(p, g, true) } -> std::same_as<typename L::State>;
    };

// A law that returns implicit (stiff) damping coefficients declares `static constexpr bool
// implicit_damping = true;` so the integrator solves for them; the default is explicit only.
template <class L>
constexpr bool has_implicit_damping() {
  if constexpr (requires { L::implicit_damping; }) return L::implicit_damping;
  else return false;
}

// ---- thermal mechanisms --------------------------------------------------------------------
// What a surface (per-particle) mechanism sees of one particle.
struct SurfaceContext {
  double radius = 0;                    // R [m]
  double temperature = 0;               // T [K]
  double environment_temperature = 0;   // T_env(t) [K], from the furnace program
  unsigned flags = 0;                   // particle flags (tms::flag::outer, ...)
};

// A pair mechanism (conduction): static double heat_into_i(const Params&, const ContactGeometry&)
// returns the heat flow into i [W]; j receives the opposite, so the pair conserves heat exactly.
template <class M>
concept PairHeatMechanism = requires { typename M::Params; } &&
    requires(const typename M::Params& p, const ContactGeometry& g) {
      { M::heat_into_i(p, g) } -> std::convertible_to<double>;
    };

// A particle mechanism (radiation, convection): static double heat(const Params&, const
// SurfaceContext&) returns the heat flow into the particle [W].
template <class M>
concept ParticleHeatMechanism = requires { typename M::Params; } &&
    requires(const typename M::Params& p, const SurfaceContext& c) {
      { M::heat(p, c) } -> std::convertible_to<double>;
    };

template <class M>
concept ThermalMechanism = PairHeatMechanism<M> || ParticleHeatMechanism<M>;

// Material properties: specific heat c_p(T) [J/(kg K)] and conductivity kappa(T) [W/(m K)], T in K.
template <class P>
concept MaterialProperties = requires { typename P::Params; } &&
    requires(const typename P::Params& p, double T) {
      { P::heat_capacity(p, T) } -> std::convertible_to<double>;
      { P::conductivity(p, T) } -> std::convertible_to<double>;
    };

// ---- backends ------------------------------------------------------------------------------
// A backend is a tag type with an instance (ArborX/Thrust style) that every algorithm takes first.
// It names its storage (`template <class T> using vector`) and provides parallel_for, reductions,
// scans and sorts as free functions found by argument-dependent lookup in namespace tms.
template <class B>
concept Backend = requires { typename B::template vector<double>; typename B::template vector<int>; } &&
    requires { { B::name } -> std::convertible_to<const char*>; };

// A kernel's launch shape, a compile-time hint for backends that launch thread blocks (CUDA: threads
// per block, and the blocks per multiprocessor that __launch_bounds__ asks the register allocator to
// make room for; 0 = no request). Host backends ignore it: parallel_for(b, n, f, shape) is
// parallel_for(b, n, f) for every backend without its own overload.
// LanesPerItem: how many threads of a warp share one item of parallel_for_lanes (1, 2, 4, 8, 16 or 32).
template <unsigned ThreadsPerBlock = 256, unsigned MinBlocksPerSM = 0, unsigned LanesPerItem = 1>
struct LaunchShape {
  static_assert(ThreadsPerBlock > 0 && ThreadsPerBlock % 32 == 0 && ThreadsPerBlock <= 1024,
                "LaunchShape: threads per block must be a multiple of 32 in [32, 1024]");
  static_assert(LanesPerItem > 0 && LanesPerItem <= 32 && (LanesPerItem & (LanesPerItem - 1)) == 0,
                "LaunchShape: lanes per item must be a power of two up to 32");
  static constexpr unsigned threads_per_block = ThreadsPerBlock;
  static constexpr unsigned min_blocks_per_sm = MinBlocksPerSM;
  static constexpr unsigned lanes_per_item = LanesPerItem;
};

template <class B, class F, unsigned T, unsigned M, unsigned L>
void parallel_for(const B& backend, std::size_t n, F f, LaunchShape<T, M, L>) {
  parallel_for(backend, n, f);
}

// The split of a loop among host threads, kept between calls of parallel_for_balanced (one per loop).
struct LoopBalance {
  std::vector<std::size_t> bounds;  // part t is [bounds[t], bounds[t + 1])
  std::vector<double> seconds;      // each part's time in the last call [s]
};

// parallel_for for a loop whose cost per index varies along the range (a temperature gradient puts the
// sintering contacts at one end of a bed sorted by height). Backends that give each thread one
// contiguous part (OpenMP) move the parts' bounds from call to call toward equal measured time per part;
// the others run parallel_for. Which thread runs an index never changes a result (the indices are
// independent), so this changes the schedule only.
// items_per_index: how many elementary items one index stands for (a block of pairs), so that a backend
// can tell a loop worth its threads from a short one.
template <class B, class F, unsigned T, unsigned M, unsigned L>
void parallel_for_balanced(const B& backend, LoopBalance&, std::size_t n, F f, LaunchShape<T, M, L> shape,
                           std::size_t items_per_index = 1) {
  (void)items_per_index;
  parallel_for(backend, n, f, shape);
}

// How many listed pairs the gather schedule's pair pass takes at a time: 1 (GPU backends: a thread per
// pair), more on host backends (OpenMP specialises it), which compute a block's overlaps first.
template <class B>
struct pair_block {
  static constexpr std::size_t value = 1;
};
template <class B>
inline constexpr std::size_t pair_block_v = pair_block<B>::value;

// The lanes that share one item of parallel_for_lanes: lanes.rank() in [0, Lanes::size), and
// lanes.broadcast(x, r), lane r's x in every lane of the item (every lane of the item must call it).
// One lane: the host backends' case.
struct SingleLane {
  static constexpr unsigned size = 1;
  TMS_HD TMS_INLINE unsigned rank() const { return 0; }
  template <class T>
  TMS_HD TMS_INLINE T broadcast(T x, unsigned) const { return x; }
};

// The lanes type a backend hands to parallel_for_lanes for a LaunchShape (SingleLane unless the backend
// specialises lanes_of: CUDA's WarpLanes). Kernels name it, because nvcc's device lambdas cannot be generic.
template <class B, unsigned LanesPerItem>
struct lanes_of {
  using type = SingleLane;
};
template <class B, class Shape>
using lanes_t = typename lanes_of<B, Shape::lanes_per_item>::type;

// f(i, lanes) for i in [0, n), each item run by LaunchShape::lanes_per_item threads together where
// the backend has lanes (CUDA), by one thread with SingleLane elsewhere.
template <class B, class F, unsigned T, unsigned M, unsigned L>
void parallel_for_lanes(const B& backend, std::size_t n, F f, LaunchShape<T, M, L>) {
  parallel_for(backend, n, [f](std::size_t i) { f(i, SingleLane{}); });
}

// The raw pointer of a std::vector (the OpenMP backend's storage). Declared here, before every library
// template that calls raw(), because argument-dependent lookup for std::vector searches namespace std only:
// a backend header included after the library headers could not supply it.
template <class T>
T* raw(std::vector<T>& v) { return v.data(); }
template <class T>
const T* raw(const std::vector<T>& v) { return v.data(); }

// Bytes a backend vector holds allocated (its capacity), for memory reports.
template <class V>
std::size_t allocated_bytes(const V& v) {
  return static_cast<std::size_t>(v.capacity()) * sizeof(typename V::value_type);
}
template <class V, class... Vs>
std::size_t allocated_bytes(const V& v, const Vs&... vs) {
  return allocated_bytes(v) + allocated_bytes(vs...);
}

}  // namespace tms
