// tms/io/particle_csv.hpp: particles as CSV, so that a user can bring a packing or keep a generated one.
//
// Format: a header line naming the columns, then one particle per line, comma-separated, SI units.
//   required: x, y, z [m], radius [m]
//   optional: vx, vy, vz [m/s], wx, wy, wz [rad/s], temperature [K], flags (unsigned integer, tms::flag
//             bits), material (integer >= 0)
// Columns may come in any order; a missing optional column takes ParticleSet::complete()'s default
// (at rest, 298.15 K unless told otherwise, no flags, material 0). Blank lines and lines starting with
// '#' are skipped; spaces around a field are allowed. Rejected, with file name and line number
// (tms::io::FormatError): unknown or repeated columns, a wrong field count, a field that is not a
// number, NaN or infinity, radius <= 0, temperature <= 0, two particles at the same position.
//
// Writing is exact: doubles are printed with std::to_chars' shortest round-trip form, so reading the
// file back gives the same bits. The file is written to a temporary beside it and renamed over the
// target, so a reader never sees a half-written file.
#pragma once

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "tms/core/particles.hpp"
#include "tms/core/vec3.hpp"
#include "tms/io/atomic_file.hpp"

namespace tms::io {

// A malformed particle file: what() is "<file>:<line>: <message>"; line 0 for the whole file.
class FormatError : public std::runtime_error {
 public:
  FormatError(std::string file, std::size_t line, const std::string& message)
      : std::runtime_error(file + ":" + std::to_string(line) + ": " + message), file_(std::move(file)), line_(line) {}
  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }

 private:
  std::string file_;
  std::size_t line_;
};

namespace detail {

enum class CsvColumn { x, y, z, radius, vx, vy, vz, wx, wy, wz, temperature, flags, material };
inline constexpr std::array<std::string_view, 13> csv_column_names = {
    "x", "y", "z", "radius", "vx", "vy", "vz", "wx", "wy", "wz", "temperature", "flags", "material"};

inline std::string_view trim(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

inline std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> out;
  for (;;) {
    const std::size_t c = line.find(',');
    out.push_back(trim(line.substr(0, c)));
    if (c == std::string_view::npos) return out;
    line.remove_prefix(c + 1);
  }
}

inline void append_double(std::string& out, double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest form that reads back exactly
  out.append(buf, res.ptr);
}

inline std::string to_text(double v) {
  std::string s;
  append_double(s, v);
  return s;
}

}  // namespace detail

// Parses CSV text; `source` names it in errors (a file name).
inline ParticleSet parse_particle_csv(std::string_view text, const std::string& source = "<particles>",
                                      double default_temperature = 298.15) {
  using detail::CsvColumn;
  std::vector<int> columns;  // per field: a CsvColumn
  bool have[13] = {};
  ParticleSet p;
  std::vector<std::size_t> line_of;  // file line of each particle
  std::size_t line_number = 0;
  bool header_done = false;
  for (std::size_t pos = 0; pos < text.size();) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    const std::string_view line = detail::trim(text.substr(pos, eol - pos));
    pos = eol + 1;
    ++line_number;
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string_view> fields = detail::split_fields(line);
    const auto fail = [&](const std::string& why) { return FormatError(source, line_number, why); };
    if (!header_done) {
      for (std::string_view f : fields) {
        const auto it = std::find(detail::csv_column_names.begin(), detail::csv_column_names.end(), f);
        if (it == detail::csv_column_names.end()) {
          std::string known;
          for (std::string_view k : detail::csv_column_names) {
            if (!known.empty()) known += ',';
            known += k;
          }
          throw fail("unknown column '" + std::string(f) + "' in the header (known: " + known + ")");
        }
        const int c = static_cast<int>(it - detail::csv_column_names.begin());
        if (have[c]) throw fail("column '" + std::string(f) + "' appears twice in the header");
        have[c] = true;
        columns.push_back(c);
      }
      for (int c = 0; c < 4; ++c)
        if (!have[c])
          throw fail("the header lacks the required column '" + std::string(detail::csv_column_names[c]) +
                     "' (required: x,y,z,radius)");
      header_done = true;
      continue;
    }
    if (fields.size() != columns.size())
      throw fail("expected " + std::to_string(columns.size()) + " fields, found " + std::to_string(fields.size()));
    double v[13] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, default_temperature, 0, 0};
    unsigned flags = 0;
    int material = 0;
    for (std::size_t k = 0; k < fields.size(); ++k) {
      const std::string_view f = fields[k];
      const int c = columns[k];
      const std::string name(detail::csv_column_names[static_cast<std::size_t>(c)]);
      const char* b = f.data();
      const char* e = f.data() + f.size();
      if (c == static_cast<int>(CsvColumn::flags)) {
        const auto [ptr, ec] = std::from_chars(b, e, flags);
        if (f.empty() || ec != std::errc{} || ptr != e)
          throw fail("column 'flags': '" + std::string(f) + "' is not an unsigned integer");
      } else if (c == static_cast<int>(CsvColumn::material)) {
        const auto [ptr, ec] = std::from_chars(b, e, material);
        if (f.empty() || ec != std::errc{} || ptr != e || material < 0)
          throw fail("column 'material': '" + std::string(f) + "' is not an integer >= 0");
      } else {
        double d = 0;
        const auto [ptr, ec] = std::from_chars(b, e, d);
        if (f.empty() || ec != std::errc{} || ptr != e)
          throw fail("column '" + name + "': '" + std::string(f) + "' is not a number");
        if (!std::isfinite(d)) throw fail("column '" + name + "': " + std::string(f) + " is not finite");
        v[c] = d;
      }
    }
    if (!(v[3] > 0)) throw fail("radius must be > 0 m, got " + detail::to_text(v[3]));
    if (!(v[10] > 0)) throw fail("temperature must be > 0 K, got " + detail::to_text(v[10]));
    p.position.push_back({v[0], v[1], v[2]});
    p.radius.push_back(v[3]);
    p.velocity.push_back({v[4], v[5], v[6]});
    p.angular_velocity.push_back({v[7], v[8], v[9]});
    p.temperature.push_back(v[10]);
    p.flags.push_back(flags);
    p.material.push_back(material);
    line_of.push_back(line_number);
  }
  if (!header_done) throw FormatError(source, 0, "no header line (expected at least x,y,z,radius)");
  // Two particles at one position: sort by position, compare neighbours.
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto key = [&](std::size_t i) {
    const Vec3& x = p.position[i];
    return std::array<double, 3>{x.x, x.y, x.z};
  };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b) || (key(a) == key(b) && a < b); });
  for (std::size_t k = 1; k < order.size(); ++k)
    if (p.position[order[k]] == p.position[order[k - 1]])
      throw FormatError(source, line_of[order[k]],
                        "particle at the same position as the particle on line " + std::to_string(line_of[order[k - 1]]));
  return p;
}

// Reads a particle CSV file (see the header comment). Throws FormatError for malformed content,
// std::runtime_error when the file cannot be read.
inline ParticleSet read_particle_csv(const std::filesystem::path& path, double default_temperature = 298.15) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("tms::io::read_particle_csv: cannot open '" + path.string() + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw std::runtime_error("tms::io::read_particle_csv: read error in '" + path.string() + "'");
  return parse_particle_csv(ss.str(), path.string(), default_temperature);
}

// The CSV text of a particle set: all columns, in the order of the header comment. The optional fields
// may be empty (then their defaults are written); a field of another length than the positions is an
// error, as are non-finite values.
inline std::string format_particle_csv(const ParticleSet& p) {
  const std::size_t n = p.size();
  const auto check = [&](std::size_t size, const char* name) {
    if (size != n && !(size == 0 && std::string_view(name) != "radius"))
      throw std::invalid_argument(std::string("tms::io::format_particle_csv: ParticleSet.") + name + " has " +
                                  std::to_string(size) + " entries for " + std::to_string(n) + " particles");
  };
  check(p.radius.size(), "radius");
  check(p.velocity.size(), "velocity");
  check(p.angular_velocity.size(), "angular_velocity");
  check(p.temperature.size(), "temperature");
  check(p.flags.size(), "flags");
  check(p.material.size(), "material");
  std::string out = "x,y,z,radius,vx,vy,vz,wx,wy,wz,temperature,flags,material\n";
  out.reserve(out.size() + n * 160);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 v = p.velocity.empty() ? Vec3{} : p.velocity[i];
    const Vec3 w = p.angular_velocity.empty() ? Vec3{} : p.angular_velocity[i];
    const double values[11] = {p.position[i].x, p.position[i].y, p.position[i].z, p.radius[i], v.x, v.y, v.z,
                               w.x, w.y, w.z, p.temperature.empty() ? 298.15 : p.temperature[i]};
    for (double d : values) {
      if (!std::isfinite(d))
        throw std::invalid_argument("tms::io::format_particle_csv: particle " + std::to_string(i) +
                                    " has a non-finite value");
      detail::append_double(out, d);
      out += ',';
    }
    out += std::to_string(p.flags.empty() ? 0u : p.flags[i]);
    out += ',';
    out += std::to_string(p.material.empty() ? 0 : p.material[i]);
    out += '\n';
  }
  return out;
}

// Writes the particles to `path` atomically (temporary file beside it, then rename).
inline void write_particle_csv(const std::filesystem::path& path, const ParticleSet& particles) {
  write_file_atomic(path, format_particle_csv(particles));
}

}  // namespace tms::io
