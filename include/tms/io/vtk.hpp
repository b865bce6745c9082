// tms/io/vtk.hpp: ParaView output. One VTK XML UnstructuredGrid (.vtu) per snapshot, particles as
// vertex cells with point data, in plain ASCII (the simplest format every VTK reader accepts), plus a
// .pvd collection listing the snapshots with their times; a run over MPI ranks writes one .vtu piece per
// rank and a .pvtu that joins them (pvtu_text). In ParaView: open the .pvd, apply a Glyph
// filter (sphere, scale by "radius", factor 2) to see spheres. Host only; files written atomically.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "tms/core/fields.hpp"
#include "tms/core/particles.hpp"
#include "tms/core/vec3.hpp"
#include "tms/io/atomic_file.hpp"

namespace tms {

// Per-particle fields beyond what a ParticleSet holds (empty: not written).
struct VtuFields {
  std::vector<double> coordination;  // contacts with delta > 0
  std::vector<double> neck_ratio;    // mean r_c/R of the particle's contacts
  std::vector<std::pair<std::string, std::vector<double>>> extra;  // any further scalar fields
  bool material = false;  // write the material ids even where all are 0 (the pieces of one .pvtu list the same arrays)
};

namespace detail {
inline void vtu_scalars(std::string& out, const char* name, const char* type, std::size_t n,
                        const auto& value) {
  out += "        <DataArray type=\"";
  out += type;
  out += "\" Name=\"";
  out += name;
  out += "\" format=\"ascii\">\n";
  char buf[64];
  for (std::size_t i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, i % 8 == 7 || i + 1 == n ? "%.9g\n" : "%.9g ", static_cast<double>(value(i)));
    out += buf;
  }
  out += "        </DataArray>\n";
}
inline void vtu_vectors(std::string& out, const char* name, std::size_t n, const auto& value) {
  out += "        <DataArray type=\"Float64\" Name=\"";
  out += name;
  out += "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  char buf[96];
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 v = value(i);
    std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g\n", v.x, v.y, v.z);
    out += buf;
  }
  out += "        </DataArray>\n";
}
}  // namespace detail

// The VTU text of one snapshot: the points (positions), then a data array per field of the particle
// fields' list that is marked for VTU (tms/core/fields.hpp: radius, velocity, temperature, the flags bit
// by bit as outer and defect; the material ids where any is not 0), the observer fields of `f`, and every
// user field of the set
// (ParticleSet::fields: one array, 1 or 3 components, named after the field).
inline std::string vtu_text(const ParticleSet& p, const VtuFields& f = {}) {
  const std::size_t n = p.size();
  auto need = [n](std::size_t size, const std::string& what) {
    if (size != 0 && size != n)
      throw std::invalid_argument("vtu: field " + what + " has " + std::to_string(size) + " values for " +
                                  std::to_string(n) + " particles");
  };
  need(p.radius.size(), "radius");
  need(f.coordination.size(), "coordination");
  need(f.neck_ratio.size(), "neck_ratio");
  for (const auto& u : p.fields) {
    if (u.components != 1 && u.components != 3)
      throw std::invalid_argument("vtu: field " + u.name + " has " + std::to_string(u.components) + " components; allowed: 1 or 3");
    need(u.values.size() / u.components, u.name);
  }
  std::string out;
  out.reserve(n * 160 + 1024);
  out += "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  out += "  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfCells=\"" +
         std::to_string(n) + "\">\n";
  out += "      <PointData Scalars=\"temperature\">\n";
  for_each_field(CoreStateFields{}, [&](auto fld) {
    using F = decltype(fld);
    using T = typename F::value_type;
    const auto& values = F::of(p);
    if constexpr (F::vtu) {
      if (values.size() != n) return;
      if constexpr (std::is_same_v<F, field::Flags>) {
        detail::vtu_scalars(out, "outer", "Int32", n, [&](std::size_t i) { return (values[i] & flag::outer) ? 1 : 0; });
        detail::vtu_scalars(out, "defect", "Int32", n, [&](std::size_t i) { return (values[i] & flag::defect) ? 1 : 0; });
      } else if constexpr (std::is_same_v<T, Vec3>) {
        detail::vtu_vectors(out, F::name, n, [&](std::size_t i) { return values[i]; });
      } else {
        detail::vtu_scalars(out, F::name, "Float64", n, [&](std::size_t i) { return values[i]; });
      }
    }
  });
  // The material ids where there is more than one (a body of two powders).
  if (p.material.size() == n && (f.material || std::any_of(p.material.begin(), p.material.end(), [](int m) { return m != 0; })))
    detail::vtu_scalars(out, "material", "Int32", n, [&](std::size_t i) { return p.material[i]; });
  if (f.coordination.size() == n)
    detail::vtu_scalars(out, "coordination", "Float64", n, [&](std::size_t i) { return f.coordination[i]; });
  if (f.neck_ratio.size() == n)
    detail::vtu_scalars(out, "neck_ratio", "Float64", n, [&](std::size_t i) { return f.neck_ratio[i]; });
  for (const auto& [name, values] : f.extra) {
    need(values.size(), name);
    if (values.size() == n) detail::vtu_scalars(out, name.c_str(), "Float64", n, [&](std::size_t i) { return values[i]; });
  }
  for (const auto& u : p.fields) {
    if (u.values.size() != n * u.components) continue;
    if (u.components == 1) detail::vtu_scalars(out, u.name.c_str(), "Float64", n, [&](std::size_t i) { return u.values[i]; });
    else detail::vtu_vectors(out, u.name.c_str(), n, [&](std::size_t i) { return Vec3{u.values[3 * i], u.values[3 * i + 1], u.values[3 * i + 2]}; });
  }
  out += "      </PointData>\n      <Points>\n";
  out += "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  {
    char buf[96];
    for (std::size_t i = 0; i < n; ++i) {
      std::snprintf(buf, sizeof buf, "%.12g %.12g %.12g\n", p.position[i].x, p.position[i].y, p.position[i].z);
      out += buf;
    }
  }
  out += "        </DataArray>\n      </Points>\n      <Cells>\n";
  detail::vtu_scalars(out, "connectivity", "Int64", n, [](std::size_t i) { return static_cast<double>(i); });
  detail::vtu_scalars(out, "offsets", "Int64", n, [](std::size_t i) { return static_cast<double>(i + 1); });
  detail::vtu_scalars(out, "types", "UInt8", n, [](std::size_t) { return 1.0; });  // VTK_VERTEX
  out += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  return out;
}

inline void write_vtu(const std::filesystem::path& path, const ParticleSet& p, const VtuFields& f = {}) {
  write_file_atomic(path, vtu_text(p, f));
}

// A parallel snapshot (.pvtu): the pieces (.vtu file names relative to the .pvtu, each written by
// vtu_text with the same arrays) as one data set; the arrays are declared as in `piece_text`, any one of
// the pieces' texts.
inline std::string pvtu_text(const std::string& piece_text, const std::vector<std::string>& pieces) {
  std::string out = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PUnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  out += "  <PUnstructuredGrid GhostLevel=\"0\">\n    <PPointData Scalars=\"temperature\">\n";
  const std::size_t data = piece_text.find("<PointData"), end = piece_text.find("</PointData>");
  if (data == std::string::npos || end == std::string::npos) throw std::invalid_argument("pvtu: the piece has no point data");
  for (std::size_t at = piece_text.find("<DataArray", data); at < end; at = piece_text.find("<DataArray", at + 1)) {
    const std::size_t close = piece_text.find(" format=", at);  // type, Name and NumberOfComponents come first
    out += "      <PDataArray" + piece_text.substr(at + 10, close - at - 10) + "/>\n";
  }
  out += "    </PPointData>\n    <PPoints>\n      <PDataArray type=\"Float64\" NumberOfComponents=\"3\"/>\n    </PPoints>\n";
  for (const auto& name : pieces) out += "    <Piece Source=\"" + name + "\"/>\n";
  out += "  </PUnstructuredGrid>\n</VTKFile>\n";
  return out;
}

// A .pvd collection: (time, file name relative to the .pvd, part) per snapshot. Files of one time with
// different parts are shown together (the particles' .vtu as part 0, the walls' .vtp as part 1:
// tms/io/wall_vtk.hpp).
struct PvdEntry {
  double time;
  std::string file;
  int part = 0;
};

inline std::string pvd_text(const std::vector<PvdEntry>& entries) {
  std::string out = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n";
  char buf[64];
  for (const auto& e : entries) {
    std::snprintf(buf, sizeof buf, "%.9g", e.time);
    out += "    <DataSet timestep=\"" + std::string(buf) + "\" group=\"\" part=\"" + std::to_string(e.part) + "\" file=\"" +
           e.file + "\"/>\n";
  }
  out += "  </Collection>\n</VTKFile>\n";
  return out;
}

inline void write_pvd(const std::filesystem::path& path, const std::vector<PvdEntry>& entries) {
  write_file_atomic(path, pvd_text(entries));
}

}  // namespace tms
