#pragma once
// Small lattices and materials the tests share.
#include <random>
#include <vector>

#include "latdem/dem/lattice_model.hpp"
#include "latdem/lattice/node_set.hpp"

namespace latdem::test {

/// The paper's material (Section 4) at a chosen Poisson's ratio, plane stress.
inline Material paper_material(double poisson_ratio = 0.33) {
  return {17.1e9, poisson_ratio, 2500.0, 0.010, PlaneModel::plane_stress};
}

/// A plate of nx subdivisions with L = 10 mm and `rows` rows.
inline HexLattice small_lattice(int nx, int rows, double spacing = 0.01) {
  const double height = (rows - 1) * spacing * 0.8660254037844386 + 1e-9;
  return build_hex_lattice(lattice_geometry_from_spacing(nx * spacing, height, spacing));
}

/// The signed area of triangle k of a lattice or triangulation (anything
/// with `position` and `triangle_nodes`), m^2: positive counter-clockwise.
template <class Lattice>
double triangle_area(const Lattice& lattice, std::size_t k) {
  const Vec2 a = lattice.position[lattice.triangle_nodes[3 * k]],
             b = lattice.position[lattice.triangle_nodes[3 * k + 1]],
             c = lattice.position[lattice.triangle_nodes[3 * k + 2]];
  return 0.5 * cross(b - a, c - a);
}

/// The sum of its triangles' areas, m^2.
template <class Lattice>
double total_area(const Lattice& lattice) {
  double area = 0.0;
  for (std::size_t k = 0; k < lattice.triangle_nodes.size() / 3; ++k) area += triangle_area(lattice, k);
  return area;
}

/// Displacements with each component uniform in [-amplitude, amplitude], m.
inline std::vector<Vec2> random_displacement(std::size_t n, double amplitude, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> uni(-amplitude, amplitude);
  std::vector<Vec2> u(n);
  for (auto& x : u) x = {uni(gen), uni(gen)};
  return u;
}

/// Nodes that have all six neighbours.
inline NodeSet interior_nodes(const HexLattice& lattice) {
  std::vector<int> degree(lattice.node_count(), 0);
  for (std::size_t e = 0; e < lattice.spring_count(); ++e) {
    ++degree[lattice.spring_i[e]];
    ++degree[lattice.spring_j[e]];
  }
  NodeSet set;
  for (NodeId n = 0; n < degree.size(); ++n)
    if (degree[n] == 6) set.push_back(n);
  return set;
}

}  // namespace latdem::test
