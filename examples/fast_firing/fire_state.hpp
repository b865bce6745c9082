// fire_state.hpp: the run's state besides the simulation (the reference for the series rows, every
// table's rows so far, the snapshot list, the pores), and its bytes in the checkpoint's caller blob,
// so that `--resume DIR` continues bit-identically to an uninterrupted run.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <tms/io/vtk.hpp>
#include <tms/sample/defects.hpp>

#include "fire_tables.hpp"

namespace fire {

namespace detail {

// A small serialisation: doubles and integers as their bytes, strings with their length.
struct Blob {
  std::string bytes;
  std::size_t pos = 0;
  void put(double v) { bytes.append(reinterpret_cast<const char*>(&v), sizeof v); }
  void put(std::uint64_t v) { bytes.append(reinterpret_cast<const char*>(&v), sizeof v); }
  void put(const std::string& s) {
    put(std::uint64_t{s.size()});
    bytes += s;
  }
  void need(std::size_t n) const {
    if (bytes.size() - pos < n) throw std::runtime_error("checkpoint: application state is truncated");
  }
  double get_double() {
    need(8);
    double v;
    std::memcpy(&v, bytes.data() + pos, 8);
    pos += 8;
    return v;
  }
  std::uint64_t get_u64() {
    need(8);
    std::uint64_t v;
    std::memcpy(&v, bytes.data() + pos, 8);
    pos += 8;
    return v;
  }
  std::string get_string() {
    const std::uint64_t n = get_u64();
    need(n);
    std::string s = bytes.substr(pos, n);
    pos += n;
    return s;
  }
};

}  // namespace detail

struct RunState {
  SeriesReference reference;
  Table series = series_table(), profiles = profile_table(), histograms = histogram_table(), section = section_table(),
        defects = defect_table();
  std::vector<tms::PvdEntry> snapshots;
  std::vector<tms::Pore> pores;
  double numerical_diameter = 0;  // d_num of the green body, so that a resumed run has the same S_a and S_l
  std::vector<double> wall_placement;  // with walls: where they were placed (fire_walls.hpp), for a resumed run

  // A run with `count` walls: series.csv takes their columns.
  void use_walls(std::size_t count) { series = series_table(count); }

  // The tables a run writes (defects.csv only with pores).
  std::vector<const Table*> tables() const {
    std::vector<const Table*> t{&series, &profiles, &histograms, &section};
    if (!pores.empty()) t.push_back(&defects);
    return t;
  }

  std::string serialise() const {
    detail::Blob b;
    const auto& i = reference.initial;
    b.put(i.centre.x), b.put(i.centre.y), b.put(i.centre.z), b.put(i.diameter), b.put(i.height), b.put(i.volume);
    b.put(reference.initial_density), b.put(reference.last_density), b.put(reference.last_time);
    b.put(series.rows()), b.put(profiles.rows()), b.put(histograms.rows()), b.put(section.rows()), b.put(defects.rows());
    b.put(std::uint64_t{snapshots.size()});
    for (const auto& e : snapshots) b.put(e.time), b.put(e.file);
    b.put(std::uint64_t{pores.size()});
    for (const auto& p : pores) b.put(p.centre.x), b.put(p.centre.y), b.put(p.centre.z), b.put(p.radius);
    b.put(numerical_diameter);
    if (!wall_placement.empty()) {  // a run with walls only, so that a run without writes what it always did
      b.put(std::uint64_t{wall_placement.size()});
      for (double v : wall_placement) b.put(v);
      b.put(reference.initial_layers.bottom), b.put(reference.initial_layers.top);
    }
    return b.bytes;
  }

  void deserialise(const std::string& bytes) {
    detail::Blob b{bytes, 0};
    auto& i = reference.initial;
    i.centre.x = b.get_double(), i.centre.y = b.get_double(), i.centre.z = b.get_double();
    i.diameter = b.get_double(), i.height = b.get_double(), i.volume = b.get_double();
    reference.initial_density = b.get_double(), reference.last_density = b.get_double(), reference.last_time = b.get_double();
    series.rows() = b.get_string(), profiles.rows() = b.get_string(), histograms.rows() = b.get_string();
    section.rows() = b.get_string(), defects.rows() = b.get_string();
    snapshots.resize(b.get_u64());
    for (auto& e : snapshots) {  // a wall snapshot is part 1 of its time (fire_loop.hpp), by its name: walls_<step>.vtp
      e.time = b.get_double(), e.file = b.get_string();
      e.part = e.file.starts_with("walls_") ? 1 : 0;
    }
    pores.resize(b.get_u64());
    for (auto& p : pores) p.centre.x = b.get_double(), p.centre.y = b.get_double(), p.centre.z = b.get_double(), p.radius = b.get_double();
    numerical_diameter = b.get_double();
    if (b.pos < b.bytes.size()) {
      wall_placement.resize(b.get_u64());
      for (double& v : wall_placement) v = b.get_double();
      reference.initial_layers.bottom = b.get_double(), reference.initial_layers.top = b.get_double();
    }
  }
};

}  // namespace fire
