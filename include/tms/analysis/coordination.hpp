// tms/analysis/coordination.hpp: contacts and coordination numbers of a packing (MODEL.md 8), on the
// host, from positions and radii alone.
//
// A contact is a pair with overlap delta = R_i + R_j - |x_j - x_i| > 0 (MODEL.md 2); contacts with the
// container walls are not counted. The coordination number Z_i of a particle is its number of contacts,
// the mean coordination number Z = 2 N_c / N.
//
// Rattlers: particles that carry no load through the contact network. Here a rattler is a particle
// with fewer than `min_contacts` contacts (default 2: a free particle or one hanging on a single
// neighbour), found iteratively: removing a rattler's contacts can turn its neighbour into one.
// Z without rattlers is 2 N_c' / N' over the remaining N' particles and their N_c' mutual contacts.
// (The jamming literature often uses min_contacts = 4 = d + 1, the minimum for a frictionless sphere.)
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "tms/core/particles.hpp"
#include "tms/core/vec3.hpp"

namespace tms {

// One contact: i < j, overlap > 0, normal from i to j.
struct Contact {
  std::uint32_t i = 0, j = 0;
  double overlap = 0;  // delta [m]
  Vec3 normal;         // unit vector from i to j
};

// Every pair with delta > 0, sorted by (i, j). A uniform grid of cells two largest radii wide, so
// the cost is linear in N for a packing.
inline std::vector<Contact> find_contacts(const std::vector<Vec3>& position, const std::vector<double>& radius) {
  const std::size_t n = position.size();
  if (radius.size() != n)
    throw std::invalid_argument("tms::find_contacts: " + std::to_string(n) + " positions but " +
                                std::to_string(radius.size()) + " radii");
  if (n > 0xffffffffu) throw std::invalid_argument("tms::find_contacts: more than 2^32 particles");
  std::vector<Contact> out;
  if (n < 2) return out;
  Vec3 lo = position[0], hi = position[0];
  double rmax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = position[i];
    if (!std::isfinite(x.x + x.y + x.z) || !(radius[i] >= 0) || !std::isfinite(radius[i]))
      throw std::invalid_argument("tms::find_contacts: particle " + std::to_string(i) +
                                  " has a non-finite position or a negative radius");
    lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
    hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
    rmax = std::max(rmax, radius[i]);
  }
  const Vec3 extent = hi - lo;
  double h = std::max(2.0 * rmax, 1e-300);
  const auto cells_for = [&](double s) {
    return (std::floor(extent.x / s) + 1) * (std::floor(extent.y / s) + 1) * (std::floor(extent.z / s) + 1);
  };
  while (cells_for(h) > 4.0 * static_cast<double>(n) + 64.0) h *= 1.25;  // dilute: fewer, larger cells
  const long long nx = static_cast<long long>(std::floor(extent.x / h)) + 1;
  const long long ny = static_cast<long long>(std::floor(extent.y / h)) + 1;
  const long long nz = static_cast<long long>(std::floor(extent.z / h)) + 1;
  const auto axis = [&](double u, long long m) {
    const long long c = static_cast<long long>(std::floor(u / h));
    return c < 0 ? 0 : (c >= m ? m - 1 : c);
  };
  // Counting sort of the particles by cell (ascending index within a cell).
  std::vector<long long> cell(n);
  std::vector<std::size_t> start(static_cast<std::size_t>(nx * ny * nz) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 u = position[i] - lo;
    cell[i] = (axis(u.z, nz) * ny + axis(u.y, ny)) * nx + axis(u.x, nx);
    ++start[static_cast<std::size_t>(cell[i]) + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<std::uint32_t> sorted(n);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) sorted[fill[static_cast<std::size_t>(cell[i])]++] = static_cast<std::uint32_t>(i);
  }
  std::vector<Contact> row;
  for (std::size_t i = 0; i < n; ++i) {
    row.clear();
    const long long c = cell[i];
    const long long cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
    for (long long z = std::max(0LL, cz - 1); z <= std::min(nz - 1, cz + 1); ++z)
      for (long long y = std::max(0LL, cy - 1); y <= std::min(ny - 1, cy + 1); ++y) {
        const long long c0 = (z * ny + y) * nx + std::max(0LL, cx - 1), c1 = (z * ny + y) * nx + std::min(nx - 1, cx + 1);
        for (std::size_t k = start[static_cast<std::size_t>(c0)]; k < start[static_cast<std::size_t>(c1) + 1]; ++k) {
          const std::uint32_t j = sorted[k];
          if (j <= i) continue;
          const Vec3 d = position[j] - position[i];
          const double dist = norm(d), delta = radius[i] + radius[j] - dist;
          if (delta > 0) row.push_back({static_cast<std::uint32_t>(i), j, delta, dist > 0 ? d / dist : Vec3{1, 0, 0}});
        }
      }
    std::sort(row.begin(), row.end(), [](const Contact& a, const Contact& b) { return a.j < b.j; });
    out.insert(out.end(), row.begin(), row.end());
  }
  return out;
}

// Coordination numbers of n particles with the given contacts.
struct CoordinationReport {
  std::vector<int> contacts_per_particle;  // Z_i, all contacts
  std::vector<unsigned char> rattler;      // 1 for a rattler (see the header comment)
  std::size_t particles = 0;               // N
  std::size_t contacts = 0;                // N_c
  std::size_t rattlers = 0;                // N - N'
  int min_contacts = 2;                    // the rattler threshold used
  double mean = 0;                         // 2 N_c / N, rattlers included
  double mean_without_rattlers = 0;        // 2 N_c' / N'
  double max_overlap_ratio = 0;            // largest delta / (R_i + R_j) (0 without contacts or radii)
};

inline CoordinationReport coordination(std::size_t n, const std::vector<Contact>& contacts, int min_contacts = 2) {
  if (min_contacts < 0)
    throw std::invalid_argument("tms::coordination: min_contacts must be >= 0, got " + std::to_string(min_contacts));
  CoordinationReport rep;
  rep.particles = n;
  rep.contacts = contacts.size();
  rep.min_contacts = min_contacts;
  rep.contacts_per_particle.assign(n, 0);
  for (const Contact& c : contacts) {
    if (c.i >= n || c.j >= n)
      throw std::invalid_argument("tms::coordination: a contact names particle " + std::to_string(std::max(c.i, c.j)) +
                                  " of " + std::to_string(n));
    ++rep.contacts_per_particle[c.i];
    ++rep.contacts_per_particle[c.j];
  }
  rep.mean = n ? 2.0 * static_cast<double>(contacts.size()) / static_cast<double>(n) : 0.0;

  // Iterative removal: per-particle adjacency (CSR) and a work list.
  std::vector<std::size_t> off(n + 1, 0);
  for (const Contact& c : contacts) {
    ++off[c.i + 1];
    ++off[c.j + 1];
  }
  for (std::size_t i = 0; i < n; ++i) off[i + 1] += off[i];
  std::vector<std::uint32_t> adj(off[n]);
  {
    std::vector<std::size_t> fill(off.begin(), off.end() - 1);
    for (const Contact& c : contacts) {
      adj[fill[c.i]++] = c.j;
      adj[fill[c.j]++] = c.i;
    }
  }
  std::vector<int> z = rep.contacts_per_particle;
  rep.rattler.assign(n, 0);
  std::vector<std::uint32_t> work;
  for (std::size_t i = 0; i < n; ++i)
    if (z[i] < min_contacts) {
      rep.rattler[i] = 1;
      work.push_back(static_cast<std::uint32_t>(i));
    }
  while (!work.empty()) {
    const std::uint32_t i = work.back();
    work.pop_back();
    for (std::size_t k = off[i]; k < off[i + 1]; ++k) {
      const std::uint32_t j = adj[k];
      if (rep.rattler[j]) continue;
      if (--z[j] < min_contacts) {
        rep.rattler[j] = 1;
        work.push_back(j);
      }
    }
  }
  std::size_t kept_contacts = 0;
  for (const Contact& c : contacts)
    if (!rep.rattler[c.i] && !rep.rattler[c.j]) ++kept_contacts;
  for (unsigned char b : rep.rattler) rep.rattlers += b;
  const std::size_t kept = n - rep.rattlers;
  rep.mean_without_rattlers = kept ? 2.0 * static_cast<double>(kept_contacts) / static_cast<double>(kept) : 0.0;
  return rep;
}

inline CoordinationReport coordination(const std::vector<Vec3>& position, const std::vector<double>& radius,
                                       int min_contacts = 2) {
  const std::vector<Contact> contacts = find_contacts(position, radius);
  CoordinationReport rep = coordination(position.size(), contacts, min_contacts);
  for (const Contact& c : contacts)
    rep.max_overlap_ratio = std::max(rep.max_overlap_ratio, c.overlap / (radius[c.i] + radius[c.j]));
  return rep;
}

inline CoordinationReport coordination(const ParticleSet& particles, int min_contacts = 2) {
  return coordination(particles.position, particles.radius, min_contacts);
}

}  // namespace tms
