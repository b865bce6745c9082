// tms/io/wall_vtk.hpp: the walls in ParaView. One VTK XML PolyData file (.vtp) per snapshot holds
// every wall as polygons (a plane as a square about the particles, a disc as a 64-gon, a rectangle as
// a quad, a cylinder as a ring of 64 quads along its length or across the particles), with cell data
// per polygon: wall (its number), force (on the wall, a vector) [N], load [N], pressure [Pa],
// heat_flow (into the wall) [W], isothermal (0/1) and temperature [K] (an isothermal wall's, else 0).
// List it in the .pvd beside the particles' .vtu of the same time as part 1 (PvdEntry::part), and
// ParaView shows both:
//
//   tms::write_walls_vtp(dir / "walls_000010.vtp", sim.walls(), tms::bounding_box(particles));
//   entries.push_back({t, "walls_000010.vtp", 1});
//
// Host only; files written atomically.
#pragma once

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "tms/core/particles.hpp"
#include "tms/core/vec3.hpp"
#include "tms/io/atomic_file.hpp"
#include "tms/io/vtk.hpp"
#include "tms/walls/wall_system.hpp"
#include "tms/walls/walls.hpp"

namespace tms {

// The box about the particles where infinite walls are drawn: tms::bounding_box(particles)
// (tms/core/particles.hpp).
using DrawBox = ParticleBox;

// The VTP text of the walls of `walls` (where they are now) with their reports (one per wall, in order;
// empty: forces, load, pressure and heat flow written as 0).
template <class... G>
std::string walls_vtp_text(const WallSet<G...>& walls, const std::vector<WallReport>& reports, const DrawBox& box) {
  if (!reports.empty() && reports.size() != walls.size())
    throw std::invalid_argument("walls_vtp: " + std::to_string(reports.size()) + " reports for " +
                                std::to_string(walls.size()) + " walls");
  std::vector<Vec3> points;
  std::vector<std::size_t> offsets;  // end of each polygon in `points`
  std::vector<int> owner;            // the wall of each polygon
  for (int w = 0; w < static_cast<int>(walls.size()); ++w) {
    std::vector<std::vector<Vec3>> polygons;
    walls.visit(w, [&](const auto& wall) {
      std::remove_cvref_t<decltype(wall.shape)>::outline(wall.shape, box.lower, box.upper, polygons);
    });
    for (const auto& poly : polygons) {
      points.insert(points.end(), poly.begin(), poly.end());
      offsets.push_back(points.size());
      owner.push_back(w);
    }
  }
  const std::size_t cells = offsets.size();
  const auto report = [&](std::size_t c) -> WallReport {
    return reports.empty() ? WallReport{} : reports[static_cast<std::size_t>(owner[c])];
  };
  const auto thermal = [&](std::size_t c) {
    return walls.visit(owner[c], [](const auto& wall) { return wall.thermal; });
  };
  std::string out;
  out.reserve(points.size() * 64 + cells * 160 + 1024);
  out += "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  out += "  <PolyData>\n    <Piece NumberOfPoints=\"" + std::to_string(points.size()) +
         "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" + std::to_string(cells) + "\">\n";
  out += "      <CellData Scalars=\"wall\">\n";
  detail::vtu_scalars(out, "wall", "Int32", cells, [&](std::size_t c) { return static_cast<double>(owner[c]); });
  detail::vtu_vectors(out, "force", cells, [&](std::size_t c) { return report(c).force; });
  detail::vtu_scalars(out, "load", "Float64", cells, [&](std::size_t c) { return report(c).load; });
  detail::vtu_scalars(out, "pressure", "Float64", cells, [&](std::size_t c) { return report(c).pressure; });
  detail::vtu_scalars(out, "heat_flow", "Float64", cells, [&](std::size_t c) { return report(c).heat_flow; });
  detail::vtu_scalars(out, "isothermal", "Int32", cells, [&](std::size_t c) { return thermal(c).is_isothermal() ? 1.0 : 0.0; });
  detail::vtu_scalars(out, "temperature", "Float64", cells,
                      [&](std::size_t c) { return thermal(c).is_isothermal() ? thermal(c).temperature : 0.0; });
  out += "      </CellData>\n      <Points>\n";
  detail::vtu_vectors(out, "points", points.size(), [&](std::size_t k) { return points[k]; });
  out += "      </Points>\n      <Polys>\n";
  detail::vtu_scalars(out, "connectivity", "Int64", points.size(), [](std::size_t k) { return static_cast<double>(k); });
  detail::vtu_scalars(out, "offsets", "Int64", cells, [&](std::size_t c) { return static_cast<double>(offsets[c]); });
  out += "      </Polys>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return out;
}

// Writes a simulation's walls where they are now, with their reports (Simulation::walls()).
template <class System>
void write_walls_vtp(const std::filesystem::path& path, const System& walls, const DrawBox& box) {
  write_file_atomic(path, walls_vtp_text(walls.set(), walls.reports(), box));
}

}  // namespace tms
