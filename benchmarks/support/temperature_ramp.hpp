// benchmarks/support/temperature_ramp.hpp: a bed's temperatures rising linearly with height, shared by
// the backend benchmarks and the MPI benchmark (a bed across T_min holds contacts of every regime).
#pragma once

#include <algorithm>
#include <cstddef>

#include <tms/core/particles.hpp>

namespace tms_bench {

// T from T_bottom at the lowest centre to T_top at the highest [K] (fills the optional fields first).
inline void ramp_temperature(tms::ParticleSet& bed, double T_bottom, double T_top) {
  double z_lo = bed.position[0].z, z_hi = z_lo;
  for (const tms::Vec3& x : bed.position) z_lo = std::min(z_lo, x.z), z_hi = std::max(z_hi, x.z);
  bed.complete();
  for (std::size_t i = 0; i < bed.size(); ++i)
    bed.temperature[i] = T_bottom + (T_top - T_bottom) * (bed.position[i].z - z_lo) / (z_hi - z_lo);
}

}  // namespace tms_bench
