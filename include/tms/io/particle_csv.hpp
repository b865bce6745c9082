// tms/io/particle_csv.hpp: particles as CSV, so that a user can bring a packing or keep a generated one.
//
// Format: a header line naming the columns, then one particle per line, comma-separated, SI units. The
// columns come from the particle fields (tms/core/fields.hpp: CoreStateFields, then user fields):
//   required: x, y, z [m], radius [m]
//   optional: vx, vy, vz [m/s], wx, wy, wz [rad/s], temperature [K], flags (unsigned integer, tms::flag
//             bits), material (integer >= 0), and a Simulation's user fields (name, or name_x, name_y,
//             name_z for a vector) where the reader is told of them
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

#include "tms/core/fields.hpp"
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

// A user field's columns (tms/core/fields.hpp): `name` for a scalar, name_x, name_y, name_z for a vector.
struct CsvUserField {
  std::string name;
  unsigned components = 1;
};
// The user fields of a storage policy, for read_particle_csv: tms::io::csv_user_fields<Sim::storage_type>().
template <class Storage>
std::vector<CsvUserField> csv_user_fields() {
  std::vector<CsvUserField> out;
  for_each_field(typename Storage::extra_fields{}, [&](auto f) {
    using F = decltype(f);
    out.push_back({F::name, components_v<typename F::value_type>});
  });
  return out;
}

namespace detail {

// What a column holds: a real number, an unsigned integer (flags) or an integer >= 0 (material).
enum class CsvKind { real, unsigned_integer, nonnegative_integer };
struct CsvColumnInfo {
  std::string name;
  std::size_t field;      // index: the core state fields in CoreStateFields order, then the user fields
  unsigned component;     // of a vector field
  CsvKind kind;
  bool required;          // x, y, z, radius
};

template <class F>
constexpr CsvKind csv_kind() {
  if constexpr (std::is_same_v<typename F::value_type, unsigned>) return CsvKind::unsigned_integer;
  else if constexpr (std::is_same_v<typename F::value_type, int>) return CsvKind::nonnegative_integer;
  else return CsvKind::real;
}
inline std::string user_column(const CsvUserField& f, unsigned c) {
  if (f.components == 1) return f.name;
  return f.name + (c == 0 ? "_x" : c == 1 ? "_y" : "_z");
}

// Every column: the core state fields' (CoreStateFields, in order), then the user fields'.
inline std::vector<CsvColumnInfo> csv_columns(const std::vector<CsvUserField>& user = {}) {
  std::vector<CsvColumnInfo> out;
  std::size_t field = 0;
  for_each_field(CoreStateFields{}, [&](auto f) {
    using F = decltype(f);
    constexpr unsigned n = components_v<typename F::value_type>;
    for (unsigned c = 0; c < n; ++c) {
      const char* name = csv_column<F>(c);
      const bool required = std::is_same_v<F, field::Position> || std::is_same_v<F, field::Radius>;
      out.push_back({name ? std::string(name) : std::string(F::name), field, c, csv_kind<F>(), required});
    }
    ++field;
  });
  for (const auto& f : user) {
    for (unsigned c = 0; c < f.components; ++c) out.push_back({user_column(f, c), field, c, CsvKind::real, false});
    ++field;
  }
  return out;
}

// A core field's requirement beyond being finite, or nullptr: what reading and writing refuse.
template <class F>
const char* csv_requirement(double v) {
  if constexpr (std::is_same_v<F, field::Radius>) return v > 0 ? nullptr : "radius must be > 0 m";
  else if constexpr (std::is_same_v<F, field::Temperature>) return v > 0 ? nullptr : "temperature must be > 0 K";
  else return (void)v, nullptr;
}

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

// Parses CSV text; `source` names it in errors (a file name). `user_fields`: the user fields whose
// columns the file may hold (a Simulation's: csv_user_fields<storage>()); they land in ParticleSet::fields.
inline ParticleSet parse_particle_csv(std::string_view text, const std::string& source = "<particles>",
                                      double default_temperature = 298.15,
                                      const std::vector<CsvUserField>& user_fields = {}) {
  using detail::CsvKind;
  const std::vector<detail::CsvColumnInfo> known = detail::csv_columns(user_fields);
  const std::size_t core_fields = CoreStateFields::size;
  std::vector<std::size_t> columns;  // per file column: an index into `known`
  std::vector<bool> have(known.size(), false), field_given(core_fields + user_fields.size(), false);
  ParticleSet p;
  std::vector<std::size_t> line_of;  // file line of each particle
  std::size_t line_number = 0;
  bool header_done = false;
  std::vector<double> v(known.size()), defaults(known.size(), 0.0);
  for (std::size_t c = 0; c < known.size(); ++c)
    if (known[c].name == "temperature") defaults[c] = default_temperature;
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
        std::size_t c = 0;
        while (c < known.size() && known[c].name != f) ++c;
        if (c == known.size()) {
          std::string names;
          for (const auto& k : known) names += (names.empty() ? "" : ",") + k.name;
          throw fail("unknown column '" + std::string(f) + "' in the header (known: " + names + ")");
        }
        if (have[c]) throw fail("column '" + std::string(f) + "' appears twice in the header");
        have[c] = true;
        field_given[known[c].field] = true;
        columns.push_back(c);
      }
      for (std::size_t c = 0; c < known.size(); ++c)
        if (known[c].required && !have[c])
          throw fail("the header lacks the required column '" + known[c].name + "' (required: x,y,z,radius)");
      for (std::size_t k = 0; k < user_fields.size(); ++k)
        for (std::size_t c = 0; c < known.size(); ++c)
          if (known[c].field == core_fields + k && !have[c] && field_given[core_fields + k])
            throw fail("user field '" + user_fields[k].name + "' lacks its column '" + known[c].name + "'");
      for (std::size_t k = 0; k < user_fields.size(); ++k)
        if (field_given[core_fields + k]) p.field(user_fields[k].name, user_fields[k].components);
      header_done = true;
      continue;
    }
    if (fields.size() != columns.size())
      throw fail("expected " + std::to_string(columns.size()) + " fields, found " + std::to_string(fields.size()));
    v = defaults;
    for (std::size_t k = 0; k < fields.size(); ++k) {
      const std::string_view f = fields[k];
      const detail::CsvColumnInfo& col = known[columns[k]];
      const char* b = f.data();
      const char* e = f.data() + f.size();
      if (col.kind == CsvKind::unsigned_integer) {
        unsigned u = 0;
        const auto [ptr, ec] = std::from_chars(b, e, u);
        if (f.empty() || ec != std::errc{} || ptr != e)
          throw fail("column '" + col.name + "': '" + std::string(f) + "' is not an unsigned integer");
        v[columns[k]] = u;
      } else if (col.kind == CsvKind::nonnegative_integer) {
        int m = 0;
        const auto [ptr, ec] = std::from_chars(b, e, m);
        if (f.empty() || ec != std::errc{} || ptr != e || m < 0)
          throw fail("column '" + col.name + "': '" + std::string(f) + "' is not an integer >= 0");
        v[columns[k]] = m;
      } else {
        double d = 0;
        const auto [ptr, ec] = std::from_chars(b, e, d);
        if (f.empty() || ec != std::errc{} || ptr != e)
          throw fail("column '" + col.name + "': '" + std::string(f) + "' is not a number");
        if (!std::isfinite(d)) throw fail("column '" + col.name + "': " + std::string(f) + " is not finite");
        v[columns[k]] = d;
      }
    }
    // The row's values into the particle set, field by field (CoreStateFields, then the user fields).
    std::size_t c = 0;
    for_each_field(CoreStateFields{}, [&](auto fld) {
      using F = decltype(fld);
      using T = typename F::value_type;
      if constexpr (std::is_same_v<T, Vec3>) {
        F::of(p).push_back({v[c], v[c + 1], v[c + 2]});
        c += 3;
      } else {
        if (const char* why = detail::csv_requirement<F>(v[c])) throw fail(std::string(why) + ", got " + detail::to_text(v[c]));
        F::of(p).push_back(static_cast<T>(v[c]));
        c += 1;
      }
    });
    for (std::size_t k = 0; k < user_fields.size(); ++k) {
      if (field_given[core_fields + k]) {
        auto& values = p.field(user_fields[k].name, user_fields[k].components);
        for (unsigned q = 0; q < user_fields[k].components; ++q) values.push_back(v[c + q]);
      }
      c += user_fields[k].components;
    }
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
inline ParticleSet read_particle_csv(const std::filesystem::path& path, double default_temperature = 298.15,
                                     const std::vector<CsvUserField>& user_fields = {}) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("tms::io::read_particle_csv: cannot open '" + path.string() + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw std::runtime_error("tms::io::read_particle_csv: read error in '" + path.string() + "'");
  return parse_particle_csv(ss.str(), path.string(), default_temperature, user_fields);
}

// The CSV text of a particle set: every core state column (in the order of CoreStateFields), then a
// column per component of each of its user fields (ParticleSet::fields). The optional core fields may
// be empty (then their defaults are written); a field of another length than the positions is an
// error, as are values that reading would refuse.
inline std::string format_particle_csv(const ParticleSet& p) {
  const std::size_t n = p.size();
  std::vector<CsvUserField> user;
  for (const auto& f : p.fields) {
    if (f.values.size() != n * f.components)
      throw std::invalid_argument("tms::io::format_particle_csv: field '" + f.name + "' has " + std::to_string(f.values.size()) +
                                  " values for " + std::to_string(n) + " particles of " + std::to_string(f.components) +
                                  " component(s)");
    user.push_back({f.name, f.components});
  }
  std::string out;
  for (const auto& c : detail::csv_columns(user)) out += (out.empty() ? "" : ",") + c.name;
  out += '\n';
  for_each_field(CoreStateFields{}, [&](auto fld) {
    using F = decltype(fld);
    const auto size = F::of(p).size();
    if (size != n && !(size == 0 && !std::is_same_v<F, field::Radius>))
      throw std::invalid_argument(std::string("tms::io::format_particle_csv: ParticleSet.") + F::name + " has " +
                                  std::to_string(size) + " entries for " + std::to_string(n) + " particles");
  });
  out.reserve(out.size() + n * 160);
  for (std::size_t i = 0; i < n; ++i) {
    const auto bad = [&](const std::string& why) {
      return std::invalid_argument("tms::io::format_particle_csv: particle " + std::to_string(i) + " " + why);
    };
    for_each_field(CoreStateFields{}, [&](auto fld) {
      using F = decltype(fld);
      using T = typename F::value_type;
      const auto& values = F::of(p);
      if constexpr (std::is_same_v<T, Vec3>) {
        const Vec3 x = values.empty() ? Vec3{} : values[i];
        for (double d : {x.x, x.y, x.z}) {
          if (!std::isfinite(d)) throw bad("has a non-finite value");
          detail::append_double(out, d);
          out += ',';
        }
      } else if constexpr (std::is_floating_point_v<T>) {
        const double d = values.empty() ? (std::is_same_v<F, field::Temperature> ? 298.15 : 0.0) : values[i];
        if (!std::isfinite(d)) throw bad("has a non-finite value");
        if (const char* why = detail::csv_requirement<F>(d)) throw bad(std::string("breaks its requirement: ") + why);
        detail::append_double(out, d);
        out += ',';
      } else {
        out += std::to_string(values.empty() ? T{} : values[i]);
        out += ',';
      }
    });
    for (const auto& f : p.fields)
      for (unsigned c = 0; c < f.components; ++c) {
        const double d = f.values[i * f.components + c];
        if (!std::isfinite(d)) throw bad("has a non-finite value in field '" + f.name + "'");
        detail::append_double(out, d);
        out += ',';
      }
    out.back() = '\n';
  }
  return out;
}

// Writes the particles to `path` atomically (temporary file beside it, then rename).
inline void write_particle_csv(const std::filesystem::path& path, const ParticleSet& particles) {
  write_file_atomic(path, format_particle_csv(particles));
}

}  // namespace tms::io
