// tms/core/execution.hpp: how kernels are launched, written once for every backend: launch shapes,
// lanes, balanced and staged loops, raw pointers of backend vectors. A backend provides the basic
// algorithms (tms/concepts.hpp: the Backend concept lists them); the loops here have generic defaults
// built on parallel_for, which a backend overloads where it has something better (CUDA: launch shapes
// and lanes; OpenMP: balanced and staged loops). The tuning itself lives in each backend's folder.
#pragma once

#include <cstddef>
#include <type_traits>
#include <vector>

#include "tms/config.hpp"

namespace tms {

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

// A balanced loop over [0, n) whose body comes in two stages, prepare(k0, m, S* stage) (the first stage
// of indices k0 .. k0 + m - 1 into stage[0 .. m)) and finish(k, S), or in one piece, whole(k) (the same
// results: whole may take shortcuts that the staged form cannot, such as skipping work that a branch
// proves unneeded); S is named: parallel_for_staged<S>(...). settle(k, S) -> bool says whether index k needs its
// second stage; where it does not, settle has written k's results itself (as finish would have), and
// where it does, settle may have written nothing that finish reads. Backends whose cores gain from
// running the first stage over a block of indices before the second (independent chains that overlap
// in a host core) run blocks and the second stage over the indices that need it only (OpenMP: no
// unpredictable branch per index); the others call whole(k) for each index.
template <class S, class B, class Whole, class Prepare, class Settle, class Finish, unsigned T, unsigned M, unsigned L>
void parallel_for_staged(const B& backend, LoopBalance& balance, std::size_t n, Whole whole, Prepare, Settle, Finish,
                         LaunchShape<T, M, L> shape) {
  parallel_for_balanced(backend, balance, n, whole, shape);
}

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

// The raw pointer of a backend vector: raw(v) for any vector type that has a raw_access
// specialisation (std::vector here, thrust::device_vector in the CUDA backend). A class template, so
// that a backend header may come before or after the library headers: specialisations are found
// whatever the order of declaration, where an overload would have to be declared first.
template <class V>
struct raw_access;
template <class T, class A>
struct raw_access<std::vector<T, A>> {
  static T* get(std::vector<T, A>& v) { return v.data(); }
  static const T* get(const std::vector<T, A>& v) { return v.data(); }
};
template <class V>
auto raw(V& v) -> decltype(raw_access<std::remove_const_t<V>>::get(v)) {
  return raw_access<std::remove_const_t<V>>::get(v);
}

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
