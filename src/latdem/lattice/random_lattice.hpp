#pragma once
// A seeded irregular lattice over the rectangle [0, H] x [0, B]: nodes
// evenly spaced along the four sides, a Poisson-disc sample inside (no two
// nodes closer than a minimum distance r), and the Delaunay triangulation of
// them all. The same spec gives bitwise the same lattice on any IEEE-754
// machine: positions come from the counter-based generator and IEEE +, -, *, /
// and sqrt only, and the triangles are put in a canonical order.
#include <cstdint>

#include "latdem/lattice/triangulation.hpp"

namespace latdem {

struct RandomLatticeSpec {
  double length = 0.0;   ///< H, extent along x: the rectangle [0, H] x [0, B], m
  double height = 0.0;   ///< B, extent along y, m
  double spacing = 0.0;  ///< target mean edge (spring) length, m
  std::uint64_t seed = 0;
};

/// The minimum distance between any two nodes, r = spacing / c, with c the
/// measured ratio of the mean Delaunay edge length to r (random_lattice.cpp).
double random_lattice_min_distance(double spacing);

/// About how many nodes build_random_lattice makes (within a few percent for
/// more than a few hundred nodes), without building anything: used to refuse
/// lattices too big for memory. Does not check the spec.
std::uint64_t random_lattice_node_estimate(const RandomLatticeSpec& spec);

/// The lattice. Node ids increase with the row band floor(y / spacing) and,
/// within a band, with x (then y), so a band schedule can cut it into slabs of
/// y. Boundary nodes lie exactly on x = 0, x = H, y = 0 and y = B (the four
/// corners included); no other node does. Throws std::invalid_argument,
/// naming the parameter and its allowed range, for a length, height or
/// spacing that is not finite and positive, a spacing larger than the length
/// or the height, or more than 2^30 nodes.
Triangulation build_random_lattice(const RandomLatticeSpec& spec);

}  // namespace latdem
