// tms/core/detail/two_lanes.hpp: two doubles in the lanes of one SSE2 register, for host loops that
// evaluate two pairs at once (tms/core/step_physics.hpp: pair_overlaps). Each operator is one IEEE
// operation per lane (add, subtract, multiply, divide, square root: correctly rounded, as the scalar
// instructions are), so code written with TwoLanes gives each lane the bits of the same expression in
// double. Compiled where TMS_TWO_LANES is 1 (tms/config.hpp: host code of an x86-64 compiler, which always
// has SSE2); elsewhere (the GPU's code, other architectures) callers take their scalar path.
#pragma once

#include "tms/config.hpp"

#if TMS_TWO_LANES
#include <emmintrin.h>

namespace tms::detail {

struct TwoLanes {
  __m128d v;  // lane 0 (low), lane 1 (high)

  static TwoLanes of(double lane0, double lane1) { return {_mm_set_pd(lane1, lane0)}; }
  static TwoLanes load(const double* lanes) { return {_mm_loadu_pd(lanes)}; }  // lanes[0], lanes[1]
  static TwoLanes both(double x) { return {_mm_set1_pd(x)}; }
  double lane0() const { return _mm_cvtsd_f64(v); }
  double lane1() const { return _mm_cvtsd_f64(_mm_unpackhi_pd(v, v)); }
  void store(double* lane0_to, double* lane1_to) const {  // each lane straight to memory
    _mm_storel_pd(lane0_to, v);
    _mm_storeh_pd(lane1_to, v);
  }
};

TMS_INLINE TwoLanes operator+(TwoLanes a, TwoLanes b) { return {_mm_add_pd(a.v, b.v)}; }
TMS_INLINE TwoLanes operator-(TwoLanes a, TwoLanes b) { return {_mm_sub_pd(a.v, b.v)}; }
TMS_INLINE TwoLanes operator*(TwoLanes a, TwoLanes b) { return {_mm_mul_pd(a.v, b.v)}; }
TMS_INLINE TwoLanes operator/(TwoLanes a, TwoLanes b) { return {_mm_div_pd(a.v, b.v)}; }
TMS_INLINE TwoLanes sqrt(TwoLanes a) { return {_mm_sqrt_pd(a.v)}; }
// Per lane: a > b ? x : y (false where a or b is NaN, as the scalar comparison).
TMS_INLINE TwoLanes select_greater(TwoLanes a, TwoLanes b, TwoLanes x, TwoLanes y) {
  const __m128d m = _mm_cmpgt_pd(a.v, b.v);
  return {_mm_or_pd(_mm_and_pd(m, x.v), _mm_andnot_pd(m, y.v))};
}

}  // namespace tms::detail

#endif
