// tms/io/checkpoint.hpp: a binary file holding a tms::Checkpoint<State> (particles, clock, contact
// states) and an optional caller blob (an application's own counters), so that a run resumes
// bit-identically: every double is stored as its bytes. Host only; written atomically.
//
// Layout of version 3 (little-endian host assumed, checked by a marker):
//   "TMSCKPT\0"  u32 version  u32 0x01020304  u64 sizeof(ContactRecord<State>)  u64 n_particles
//   u64 n_contacts  u64 steps  f64 time  u64 signature length  u64 blob length
//   signature bytes, the particle fields' arrays (the core state fields of tms/core/fields.hpp in the
//   order of CoreStateFields: position, radius, velocity, angular velocity, temperature, flags,
//   material), u64 user field count and per user field (u64 name length, name, u32 components,
//   n x components doubles), contact records, the walls' part (u64 sizeof(WallContactRecord<State>),
//   u64 count, the particle-wall contact records, u64 sizeof(WallMotionState), u64 count, each wall's
//   motion), blob, u64 FNV-1a hash of everything before it.
// Version 2 files (no walls' part) and version 1 files (no user fields; material before flags) are
// read too.
// The signature is a caller string (e.g. the law's name and the scenario) that read_checkpoint checks.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "tms/core/checkpoint.hpp"
#include "tms/core/fields.hpp"
#include "tms/core/particles.hpp"
#include "tms/io/atomic_file.hpp"

namespace tms {

inline constexpr std::uint32_t checkpoint_version = 3;

namespace detail {
inline std::uint64_t fnv1a(const char* data, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}
template <class T>
void put(std::string& out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
void put_vector(std::string& out, const std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}
// The records of a vector with their padding bytes zeroed (a record's padding is whatever the code
// that made it left there: two runs with the same state, on one rank and on several, then write the
// same bytes).
template <class T>
void put_records(std::string& out, std::vector<T> v) {
#if defined(__has_builtin)
#if __has_builtin(__builtin_clear_padding)
  for (T& r : v) __builtin_clear_padding(&r);
#endif
#endif
  put_vector(out, v);
}

// Where two signatures first differ, for the message that refuses a checkpoint of another run.
inline std::string first_difference(const std::string& a, const std::string& b) {
  std::size_t k = 0;
  while (k < a.size() && k < b.size() && a[k] == b[k]) ++k;
  return "they differ from character " + std::to_string(k + 1) + " on";
}

struct CheckpointReader {
  const std::string& data;
  std::size_t pos;
  const std::string& file;
  void need(std::size_t bytes) const {
    if (data.size() - pos < bytes)
      throw std::runtime_error(file + ": checkpoint is truncated (" + std::to_string(data.size()) + " bytes)");
  }
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, data.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
  template <class T>
  void get_vector(std::vector<T>& v, std::size_t n) {
    if (n > (data.size() - pos) / sizeof(T)) need(n * sizeof(T));
    v.resize(n);
    if (n) std::memcpy(v.data(), data.data() + pos, n * sizeof(T));
    pos += n * sizeof(T);
  }
};
}  // namespace detail

template <class State>
std::string checkpoint_bytes(const Checkpoint<State>& cp, const std::string& signature = {}, const std::string& blob = {}) {
  using Record = ContactRecord<State>;
  static_assert(std::is_trivially_copyable_v<Record>, "contact records must be trivially copyable");
  ParticleSet p = cp.particles;
  p.complete();
  const std::uint64_t n = p.size();
  std::string out("TMSCKPT\0", 8);
  detail::put(out, checkpoint_version);
  detail::put(out, std::uint32_t{0x01020304});
  detail::put(out, std::uint64_t{sizeof(Record)});
  detail::put(out, n);
  detail::put(out, std::uint64_t{cp.contacts.size()});
  detail::put(out, std::uint64_t{cp.steps});
  detail::put(out, cp.time);
  detail::put(out, std::uint64_t{signature.size()});
  detail::put(out, std::uint64_t{blob.size()});
  out += signature;
  for_each_field(CoreStateFields{}, [&](auto f) { detail::put_vector(out, decltype(f)::of(p)); });
  detail::put(out, std::uint64_t{p.fields.size()});
  for (const auto& f : p.fields) {
    if (f.values.size() != n * f.components)
      throw std::invalid_argument("tms: checkpoint: user field '" + f.name + "' has " + std::to_string(f.values.size()) +
                                  " values for " + std::to_string(n) + " particles of " + std::to_string(f.components) +
                                  " component(s)");
    detail::put(out, std::uint64_t{f.name.size()});
    out += f.name;
    detail::put(out, std::uint32_t{f.components});
    detail::put_vector(out, f.values);
  }
  detail::put_records(out, cp.contacts);
  detail::put(out, std::uint64_t{sizeof(WallContactRecord<State>)});
  detail::put(out, std::uint64_t{cp.wall_contacts.size()});
  detail::put_records(out, cp.wall_contacts);
  detail::put(out, std::uint64_t{sizeof(WallMotionState)});
  detail::put(out, std::uint64_t{cp.walls.size()});
  detail::put_records(out, cp.walls);
  out += blob;
  detail::put(out, detail::fnv1a(out.data(), out.size()));
  return out;
}

template <class State>
void write_checkpoint(const std::filesystem::path& path, const Checkpoint<State>& cp, const std::string& signature = {},
                      const std::string& blob = {}) {
  write_file_atomic(path, checkpoint_bytes(cp, signature, blob));
}

// Reads a checkpoint; throws std::runtime_error naming the file and what is wrong (not a checkpoint,
// other version, other contact law, other signature, truncated, corrupted). `blob` receives the
// caller's bytes if given.
template <class State>
Checkpoint<State> read_checkpoint(const std::filesystem::path& path, const std::string& expected_signature = {},
                                  std::string* blob = nullptr) {
  using Record = ContactRecord<State>;
  const std::string file = path.string();
  const std::string data = read_file(path);
  if (data.size() < 8 + 8 || std::memcmp(data.data(), "TMSCKPT\0", 8) != 0)
    throw std::runtime_error(file + ": not a tms checkpoint");
  if (data.size() < 16 + 8) throw std::runtime_error(file + ": checkpoint is truncated");
  std::uint64_t stored;
  std::memcpy(&stored, data.data() + data.size() - 8, 8);
  detail::CheckpointReader r{data, 8, file};
  const auto version = r.get<std::uint32_t>();
  if (version < 1 || version > checkpoint_version)
    throw std::runtime_error(file + ": checkpoint version " + std::to_string(version) + ", this program reads versions 1 to " +
                             std::to_string(checkpoint_version));
  if (r.get<std::uint32_t>() != 0x01020304u) throw std::runtime_error(file + ": checkpoint from a machine of other byte order");
  if (detail::fnv1a(data.data(), data.size() - 8) != stored)
    throw std::runtime_error(file + ": checkpoint is corrupted or truncated (checksum mismatch)");
  const auto record_size = r.get<std::uint64_t>();
  if (record_size != sizeof(Record))
    throw std::runtime_error(file + ": checkpoint holds contact records of " + std::to_string(record_size) +
                             " bytes, this program's contact law uses " + std::to_string(sizeof(Record)) +
                             " (written with another contact law or build)");
  const auto n = r.get<std::uint64_t>(), nc = r.get<std::uint64_t>();
  Checkpoint<State> cp;
  cp.steps = static_cast<std::size_t>(r.get<std::uint64_t>());
  cp.time = r.get<double>();
  const auto sig_len = r.get<std::uint64_t>(), blob_len = r.get<std::uint64_t>();
  r.need(sig_len);
  const std::string signature = data.substr(r.pos, sig_len);
  r.pos += sig_len;
  if (!expected_signature.empty() && signature != expected_signature)
    throw std::runtime_error(file + ": checkpoint was written by another run:\n  its signature: " + signature +
                             "\n  this run's:     " + expected_signature + "\n  (" + detail::first_difference(signature, expected_signature) + ")");
  ParticleSet& p = cp.particles;
  if (version == 1) {
    r.get_vector(p.position, n);
    r.get_vector(p.radius, n);
    r.get_vector(p.velocity, n);
    r.get_vector(p.angular_velocity, n);
    r.get_vector(p.temperature, n);
    r.get_vector(p.material, n);
    r.get_vector(p.flags, n);
  } else {
    for_each_field(CoreStateFields{}, [&](auto f) { r.get_vector(decltype(f)::of(p), n); });
    const auto user = r.get<std::uint64_t>();
    if (user > 1024) throw std::runtime_error(file + ": checkpoint is corrupted (" + std::to_string(user) + " user fields)");
    for (std::uint64_t k = 0; k < user; ++k) {
      FieldValues f;
      const auto len = r.get<std::uint64_t>();
      r.need(len);
      f.name = data.substr(r.pos, len);
      r.pos += len;
      f.components = r.get<std::uint32_t>();
      if (f.components != 1 && f.components != 3)
        throw std::runtime_error(file + ": checkpoint is corrupted (user field '" + f.name + "' of " + std::to_string(f.components) + " components)");
      r.get_vector(f.values, n * f.components);
      p.fields.push_back(std::move(f));
    }
  }
  r.get_vector(cp.contacts, nc);
  if (version >= 3) {
    const auto wall_record = r.get<std::uint64_t>();
    if (wall_record != sizeof(WallContactRecord<State>))
      throw std::runtime_error(file + ": checkpoint holds wall contact records of " + std::to_string(wall_record) +
                               " bytes, this program's contact law uses " + std::to_string(sizeof(WallContactRecord<State>)) +
                               " (written with another contact law or build)");
    r.get_vector(cp.wall_contacts, r.get<std::uint64_t>());
    const auto motion_record = r.get<std::uint64_t>();
    if (motion_record != sizeof(WallMotionState))
      throw std::runtime_error(file + ": checkpoint holds wall motions of " + std::to_string(motion_record) +
                               " bytes, this program's are " + std::to_string(sizeof(WallMotionState)) + " (another build)");
    r.get_vector(cp.walls, r.get<std::uint64_t>());
  }
  r.need(blob_len);
  if (blob) *blob = data.substr(r.pos, blob_len);
  r.pos += blob_len;
  if (r.pos + 8 != data.size()) throw std::runtime_error(file + ": checkpoint has unexpected trailing bytes");
  return cp;
}

}  // namespace tms
