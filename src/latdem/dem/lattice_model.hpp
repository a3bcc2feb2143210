#pragma once
// The discrete system the integrator advances: lumped masses and connection
// elements, each field in its own contiguous array (structure of arrays), so
// the hot loops read only what they need and a later GPU or MPI port can move
// them as flat buffers.
#include <cstdint>
#include <optional>
#include <vector>

#include "latdem/core/vec2.hpp"
#include "latdem/dem/band_schedule.hpp"
#include "latdem/fracture/damage_criterion.hpp"
#include "latdem/lattice/hex_lattice.hpp"
#include "latdem/lattice/triangulation.hpp"
#include "latdem/material/material.hpp"
#include "latdem/springs/spring_law_parameters.hpp"
#include "latdem/springs/spring_model.hpp"

namespace latdem {

/// How a spring measures its elongation.
enum class Kinematics {
  small,   ///< h = n0 . (u_j - u_i), force along the rest direction n0 (Eqs. 4-5)
  finite,  ///< h = |x_j - x_i| - L, force along the current line: rotation invariant
};

/// How the lattice treats its free edges (docs/model.md section 6).
enum class BoundaryTreatment {
  paper,       ///< every spring K, every particle m = sqrt(3)/2 L^2 s rho (Eq. 2)
  consistent,  ///< K/2 per bordering triangle; mass = rho s (1/3 of each triangle's area)
};

struct SpringArrays : SpringLawParameters {
  std::vector<NodeId> node_i;
  std::vector<NodeId> node_j;
  std::vector<Vec2> rest_direction;  ///< n0 = (X_j - X_i) / L, unit
  std::vector<double> rest_length;   ///< L, m

  [[nodiscard]] std::size_t size() const { return node_i.size(); }
};

/// Three-body terms on the lattice triangles (the central_area model):
/// energy (1/2) C (A - A0)^2 / A0 per triangle, A the (current or linearised)
/// area. A triangle whose edge springs include a broken one carries none.
struct TriangleAreaTerms {
  std::vector<NodeId> nodes;      ///< 3 per triangle, counter-clockwise
  std::vector<SpringId> springs;  ///< its 3 edges, for rupture
  std::vector<double> rest_area;  ///< A0, m^2
  std::vector<double> stiffness;  ///< C, N/m (may be negative: see spring_area_constants)

  [[nodiscard]] std::size_t size() const { return rest_area.size(); }
  [[nodiscard]] bool empty() const { return rest_area.empty(); }
};

/// The edge couplings of the triangle_springs law (triangle_springs.hpp):
/// energy M_kl h_k h_l for each pair of a triangle's edges, h the edges'
/// elongations (their own springs K = M_kk are in SpringArrays). A triangle
/// with a broken edge spring carries none.
struct TriangleCouplingTerms {
  std::vector<SpringId> springs;  ///< 3 per triangle: edges 0, 1, 2
  std::vector<double> coupling;   ///< 3 per triangle: M_01, M_12, M_20, N/m (either sign)
  /// 3 per triangle: M_00, M_11, M_22, N/m, its share of each edge's spring
  /// (the spring's K is the sum over its triangles, in triangle order).
  std::vector<double> edge_stiffness;
  /// 1 per triangle: rho s A / 3, kg, the share of its mass each corner's
  /// particle holds (no particle holds less than the sum of its triangles').
  std::vector<double> corner_mass;

  [[nodiscard]] std::size_t size() const { return coupling.size() / 3; }
  [[nodiscard]] bool empty() const { return coupling.empty(); }
};

struct LatticeModel {
  /// What its elements are made of (spring_model.hpp), which says which of
  /// the arrays below it fills and which terms the passes evaluate.
  SpringModel spring_model = SpringModel::k1;
  std::vector<Vec2> reference_position;  ///< X, m
  std::vector<double> mass;              ///< m_i, kg
  std::vector<double> inverse_mass;      ///< 1/m_i, 1/kg
  SpringArrays springs;
  TriangleAreaTerms area;
  TriangleCouplingTerms couplings;
  Kinematics kinematics = Kinematics::small;
  /// How the force pass shares the lattice among threads (empty: one band).
  BandSchedule schedule;
  /// Softening triangle springs (dem/triangle_damage.hpp): their curve and
  /// criterion, with SpringArrays' capacity and softening_energy per spring.
  std::optional<TriangleDamageLaw> triangle_damage;
  /// A window of a larger model (model_window.hpp): the springs along its
  /// edge rows lack their triangles beyond it (their stiffness is the
  /// whole's); they join particles whose forces it never uses.
  bool window = false;

  [[nodiscard]] std::size_t node_count() const { return mass.size(); }
  [[nodiscard]] SpringModelTerms terms() const { return spring_model_terms(spring_model); }
  /// Spring e's midpoint in the reference configuration, m: where the
  /// break records (breaks.csv, summary.json, the Python module) place it.
  [[nodiscard]] Vec2 spring_midpoint(SpringId e) const {
    return 0.5 * (reference_position[springs.node_i[e]] + reference_position[springs.node_j[e]]);
  }
};

struct LatticeModelOptions {
  SpringModel spring_model = SpringModel::k1;
  Kinematics kinematics = Kinematics::small;
  BoundaryTreatment boundary = BoundaryTreatment::paper;
  /// Bands of the step's sweep (band_schedule.hpp); 0: about 64.
  std::size_t bands = 0;
};

/// Builds masses and springs on a lattice. Throws std::invalid_argument when
/// the model refuses the material (see spring_model_refusal) or when the
/// normal+shear model is asked for finite kinematics, which it does not define
/// (a shear spring measured against fixed directions is not rotation invariant).
/// The regular lattice's fast path: its springs of length L along the three
/// row directions get those exactly, and its bands are cut by `rows`.
LatticeModel build_lattice_model(const Triangulation& lattice, const HexRows& rows, const Material& material,
                                 const LatticeModelOptions& options);
inline LatticeModel build_lattice_model(const HexLattice& lattice, const Material& material,
                                        const LatticeModelOptions& options) {
  return build_lattice_model(lattice, lattice, material, options);
}

/// The same on any triangulation (triangulation.hpp): masses rho s (1/3 of
/// each triangle's area), springs along the edges. Only per-triangle models
/// (triangle_springs) are defined there: the others' constants assume the
/// regular lattice's equilateral triangles; std::invalid_argument for them.
/// Bands by connectivity (band_schedule_by_connectivity): slabs of y for a random lattice.
LatticeModel build_lattice_model(const Triangulation& triangulation, const Material& material,
                                 const LatticeModelOptions& options);

/// Lumped particle mass m = sqrt(3)/2 L^2 s rho (Eq. 2), kg.
double particle_mass(double spacing, const Material& material);

/// No triangle: the second slot of a boundary edge's in triangles_bordering_springs.
inline constexpr std::uint32_t kNoTriangle = 0xffffffffu;
/// For each spring, the triangles among `triangle_edges` (3 springs a
/// triangle: TriangleCouplingTerms::springs, TriangleAreaTerms::springs)
/// that have it as an edge: 2 slots a spring, in triangle order, kNoTriangle
/// where fewer (a planar lattice's edge borders two triangles at most).
std::vector<std::uint32_t> triangles_bordering_springs(const std::vector<SpringId>& triangle_edges,
                                                       std::size_t spring_count);

}  // namespace latdem
