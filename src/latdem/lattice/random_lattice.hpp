#pragma once
// A seeded irregular lattice over the rectangle [0, H] x [0, B] or over any
// domain (domain.hpp): nodes evenly spaced along the boundary, a Poisson-disc
// sample inside (no two nodes closer than a minimum distance r), and the
// (constrained) Delaunay triangulation of them all. The same spec gives
// bitwise the same lattice on any IEEE-754 machine: positions come from the
// counter-based generator and IEEE +, -, *, / and sqrt only, and the
// triangles are put in a canonical order.
#include <cstddef>
#include <cstdint>

#include "latdem/lattice/domain.hpp"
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
/// `strip_rows`: how the Delaunay is taken: 0 whole, or strip by strip of
/// that many row bands floor(y / spacing), each strip's nodes alone in
/// CGAL's triangulation (a whole one holds about 200 B a node); the
/// lattice is the same to the bit either way (random_lattice.cpp says why;
/// test_random_lattice.cpp checks). By default whole below 2e5 nodes, else
/// in 16 strips or more.
inline constexpr std::size_t kAutomaticStripRows = ~std::size_t{0};
Triangulation build_random_lattice(const RandomLatticeSpec& spec, std::size_t strip_rows = kAutomaticStripRows);

/// About how many nodes build_random_lattice makes on the domain, from its
/// area and perimeter by the rectangle's fit (random_lattice.cpp). Does not
/// check its arguments.
std::uint64_t random_lattice_node_estimate(const DomainBoundary& boundary, double spacing);

/// The lattice over a domain (domain_boundary(domain, spacing)). Every vertex
/// of every loop is a node, so corners stay sharp; each loop edge is cut into
/// equal pieces between r and 2r long, except an edge shorter than r (a thin
/// notch's end), which keeps its two ends only: there, and across a gap
/// narrower than r or at a corner sharper than 60 degrees, boundary nodes may
/// be closer than r. Interior nodes are strictly inside the domain and at
/// least r from every node. The triangles are those of the constrained
/// Delaunay triangulation with every boundary edge as a constraint that lie
/// inside the domain, so no spring crosses a hole, a notch or a gap, and the
/// triangles tile exactly the polygon of the boundary nodes. Node ids
/// increase with the row band floor(y / spacing), then with x, then y.
/// A rectangle given as a domain gives a lattice as good as, but not bitwise
/// the same as, build_random_lattice(RandomLatticeSpec): the boundary nodes
/// seed the sampling in another order.
/// Which side of a loop is inside follows the even-odd rule, as in
/// DomainLocator; the loops' orientation counts only through their area.
/// Throws std::invalid_argument for a spacing that is not finite and
/// positive, no loops, a loop with fewer than 3 vertices or a non-finite one,
/// loops whose signed area is not positive, more than 2^30 nodes (or a
/// bounding box needing more than 2^32 sampling cells), or a boundary whose
/// edges cross.
Triangulation build_random_lattice(const DomainBoundary& boundary, double spacing, std::uint64_t seed,
                                   std::size_t strip_rows = kAutomaticStripRows);

}  // namespace latdem
