#pragma once
// The regular triangular lattice of the paper at any angle, clipped to any
// domain (domain.hpp): the lattice that shows the hex lattice's directional
// bias on a specimen of the user's shape, and the random lattice's regular
// counterpart on the same geometry.
#include <cstdint>

#include "latdem/core/vec2.hpp"
#include "latdem/lattice/domain.hpp"
#include "latdem/lattice/triangulation.hpp"

namespace latdem {

struct ClippedHexLatticeSpec {
  double spacing = 0.0;        ///< L, nearest-neighbour distance, m
  double angle_degrees = 0.0;  ///< the lattice's first direction a1, counter-clockwise from +x
  Vec2 origin;                 ///< one lattice node, m
};

/// About how many nodes build_clipped_hex_lattice makes (area over the
/// hexagon area sqrt(3)/2 L^2), without building anything: used to refuse
/// lattices too big for memory. Does not check its arguments.
std::uint64_t clipped_hex_lattice_node_estimate(const DomainBoundary& boundary, double spacing);

/// How far build_clipped_hex_lattice lets spec.origin lie from the domain's
/// bounding box, in spacings: a node position, the origin plus that many
/// spacings, is then within about 1e-10 L of the lattice's own.
inline constexpr double kMaxOriginSpacings = 1e6;
/// The distance of spec.origin from the box [lower_left, upper_right], in
/// spacings spec.spacing (inf when that overflows, nan when the origin is nan).
double clipped_hex_lattice_origin_spacings(Vec2 lower_left, Vec2 upper_right, const ClippedHexLatticeSpec& spec);

/// The nodes origin + i a1 + j a2 (a1 = L (cos t, sin t), a2 = a1 turned by
/// 60 degrees) and the lattice triangles (i, j)(i+1, j)(i, j+1) and
/// (i+1, j)(i+1, j+1)(i, j+1) that lie inside the domain: their corners
/// inside or on the boundary (within 1e-9 L), their centroid and edge
/// midpoints inside, no boundary edge crossing one of their edges and no
/// boundary vertex strictly inside them. So no spring crosses a hole, a notch
/// or a gap, and near a boundary that follows no lattice line the outline is
/// a staircase at most one triangle deep. Nodes of no kept triangle are
/// dropped. Node ids increase with the row band floor(y / L), then x, then y.
/// The angle's cosine and sine come from portable_trig.hpp, so the lattice is
/// bitwise the same on every machine; at angle 0 and origin (0, 0) the nodes
/// are those of the paper's lattice (hex_lattice.hpp) where both exist.
/// Throws std::invalid_argument naming the parameter and its allowed range:
/// a spacing that is not finite and positive, an angle or origin that is not
/// finite, an origin more than kMaxOriginSpacings spacings from the domain's
/// bounding box, more than 2^30 nodes, no boundary loop, or a domain that holds no
/// whole triangle of the lattice ("refine lattice.spacing").
Triangulation build_clipped_hex_lattice(const DomainBoundary& boundary, const ClippedHexLatticeSpec& spec);

}  // namespace latdem
