// tms/distributed/particle_records.hpp: particles and contacts as flat records that travel between
// ranks: a migrating particle's state (what a ParticleSet holds), every field of a particle for the
// gathers that observers read on rank 0, a contact's state keyed by its two global particle ids, and a
// (particle, wall) contact's keyed by the particle's.
// Every value travels as a double (ints, unsigneds and floats convert to double and back exactly), so
// a record is a run of doubles whose first is the particle's global id (exact below 2^53).
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "tms/config.hpp"
#include "tms/core/fields.hpp"
#include "tms/core/particles.hpp"
#include "tms/core/vec3.hpp"
#include "tms/walls/wall_action.hpp"

namespace tms::distributed {

// A value's components as doubles, and back.
template <class T>
TMS_HD TMS_INLINE void put_components(const T& v, double* out) {
  if constexpr (components_v<T> == 3) out[0] = v.x, out[1] = v.y, out[2] = v.z;
  else out[0] = static_cast<double>(v);
}
template <class T>
TMS_HD TMS_INLINE T get_components(const double* in) {
  if constexpr (components_v<T> == 3) return T{in[0], in[1], in[2]};
  else return static_cast<T>(in[0]);
}

template <class List>
struct record_width;
template <class... F>
struct record_width<FieldList<F...>> {
  static constexpr std::size_t value = (std::size_t{0} + ... + components_v<typename F::value_type>);
};
// Doubles per particle for a list of fields (a Vec3 counts 3), the global id not counted.
template <class List>
inline constexpr std::size_t record_width_v = record_width<List>::value;

// ---- a migrating particle: its global id and every state field of a ParticleSet ---------------
// Fields: the core state fields (CoreStateFields) and the storage's user fields, in that order.
template <class Storage>
struct ParticleRecords {
  using fields = concat_fields_t<CoreStateFields, typename Storage::extra_fields>;
  static constexpr std::size_t width = 1 + record_width_v<fields>;

  // Appends particle k of p (p.complete() already called, user fields as download() gives them).
  static void append(std::vector<double>& out, long long id, const ParticleSet& p, std::size_t k) {
    const std::size_t at = out.size();
    out.resize(at + width);
    double* o = out.data() + at;
    o[0] = static_cast<double>(id);
    std::size_t c = 1;
    for_each_field(CoreStateFields{}, [&](auto f) {
      using F = decltype(f);
      put_components(F::of(p)[k], o + c);
      c += components_v<typename F::value_type>;
    });
    for_each_field(typename Storage::extra_fields{}, [&](auto f) {
      using F = decltype(f);
      constexpr unsigned n = components_v<typename F::value_type>;
      const FieldValues* v = p.find_field(F::name);
      for (unsigned q = 0; q < n; ++q) o[c + q] = v ? v->values[n * k + q] : field_default<F>();
      c += n;
    });
  }

  // The records (any order) as a ParticleSet sorted by global id, with the ids.
  static ParticleSet read(const std::vector<double>& in, std::vector<long long>& ids) {
    const std::size_t n = in.size() / width;
    std::vector<std::size_t> order(n);
    for (std::size_t k = 0; k < n; ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return in[a * width] < in[b * width]; });
    ParticleSet p;
    ids.resize(n);
    for_each_field(CoreStateFields{}, [&](auto f) { decltype(f)::of(p).resize(n); });
    for_each_field(typename Storage::extra_fields{}, [&](auto f) {
      using F = decltype(f);
      constexpr unsigned c = components_v<typename F::value_type>;
      p.fields.push_back({F::name, c, std::vector<double>(n * c)});
    });
    for (std::size_t k = 0; k < n; ++k) {
      const double* r = in.data() + order[k] * width;
      ids[k] = static_cast<long long>(r[0]);
      std::size_t c = 1;
      for_each_field(CoreStateFields{}, [&](auto f) {
        using F = decltype(f);
        F::of(p)[k] = get_components<typename F::value_type>(r + c);
        c += components_v<typename F::value_type>;
      });
      std::size_t u = 0;
      for_each_field(typename Storage::extra_fields{}, [&](auto f) {
        using F = decltype(f);
        constexpr unsigned m = components_v<typename F::value_type>;
        for (unsigned q = 0; q < m; ++q) p.fields[u].values[m * k + q] = r[c + q];
        c += m;
        ++u;
      });
    }
    return p;
  }
};

// ---- a contact: the two global ids (first < second) and the law's state ------------------------
template <class State>
struct ContactPacket {
  long long first, second;
  double overlap;  // delta [m], as the sending rank computed it (ContactStore::records)
  State state;
  unsigned char live = 1;  // the law's state is live (a gathered touching pair need not be)
};

// ---- a (particle, wall) contact: the particle's global id and the slot (its particle field unused) --
template <class State>
struct WallPacket {
  long long particle;
  WallContactRecord<State> record;
};

}  // namespace tms::distributed
