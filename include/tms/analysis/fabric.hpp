// tms/analysis/fabric.hpp: the fabric tensor of the contact normals, F = (1/N_c) sum_c n_c n_c^T
// (Satake 1982; Oda 1982), and its eigenvalues, on the host. trace F = 1; an isotropic packing has
// three eigenvalues of 1/3, a packing with a preferred contact direction a larger one along it.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>

#include "tms/analysis/coordination.hpp"
#include "tms/core/particles.hpp"
#include "tms/core/vec3.hpp"

namespace tms {

struct FabricTensor {
  Eigen::Matrix3d tensor = Eigen::Matrix3d::Zero();        // F (dimensionless, trace 1)
  std::array<double, 3> eigenvalues{};                      // ascending
  Eigen::Matrix3d eigenvectors = Eigen::Matrix3d::Zero();  // column k belongs to eigenvalues[k]
  std::size_t contacts = 0;                                 // N_c

  // Largest deviation of an eigenvalue from 1/3, relative to 1/3 (0 for an isotropic fabric).
  double anisotropy() const {
    double a = 0;
    for (double l : eigenvalues) a = std::max(a, std::abs(3.0 * l - 1.0));
    return a;
  }
};

// From contact normals (any unit vectors; a zero vector is skipped).
inline FabricTensor fabric_tensor(const std::vector<Vec3>& normals) {
  FabricTensor f;
  for (const Vec3& n : normals) {
    const double l2 = norm2(n);
    if (!(l2 > 0)) continue;
    const Eigen::Vector3d u = Eigen::Vector3d(n.x, n.y, n.z) / std::sqrt(l2);
    f.tensor += u * u.transpose();
    ++f.contacts;
  }
  if (f.contacts == 0) throw std::invalid_argument("tms::fabric_tensor: no contact normals");
  f.tensor /= static_cast<double>(f.contacts);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(f.tensor);
  for (int k = 0; k < 3; ++k) f.eigenvalues[static_cast<std::size_t>(k)] = solver.eigenvalues()(k);
  f.eigenvectors = solver.eigenvectors();
  return f;
}

// From contacts (tms::find_contacts).
inline FabricTensor fabric_tensor(const std::vector<Contact>& contacts) {
  std::vector<Vec3> normals;
  normals.reserve(contacts.size());
  for (const Contact& c : contacts) normals.push_back(c.normal);
  return fabric_tensor(normals);
}

// Of a packing: every pair with overlap > 0.
inline FabricTensor fabric_tensor(const ParticleSet& particles) {
  return fabric_tensor(find_contacts(particles.position, particles.radius));
}

}  // namespace tms
