#pragma once
// The stress of each lattice triangle, read as a linear (constant-strain)
// triangle of the case's material: eps from the triangle's nodal
// displacements (small strain, eps = sym grad u of the linear interpolant),
// sigma = D eps. For triangle_springs (and central_area on the regular
// lattice) this is the lattice's own stress; for the single spring away
// from nu = 1/3 it is the stress the material would carry at that strain.
// Used for pictures and ParaView, never by the step.
#include <span>
#include <vector>

#include "latdem/core/vec2.hpp"
#include "latdem/lattice/hex_lattice.hpp"
#include "latdem/material/material.hpp"

namespace latdem {

struct TriangleStress {
  double xx = 0.0, yy = 0.0, xy = 0.0;  ///< Pa

  /// The larger principal stress, Pa: what opens a crack.
  [[nodiscard]] double max_principal() const;
  /// sqrt(sxx^2 - sxx syy + syy^2 + 3 sxy^2), the in-plane von Mises stress, Pa.
  [[nodiscard]] double von_mises() const;
};

/// One stress per triangle (3 node ids each, counter-clockwise) of the
/// reference positions X under displacements u.
std::vector<TriangleStress> triangle_stresses(std::span<const Vec2> reference_position,
                                              std::span<const NodeId> triangle_nodes, std::span<const Vec2> u,
                                              const Material& material);

}  // namespace latdem
