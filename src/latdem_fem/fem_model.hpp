#pragma once
// The paper's FEM reference (docs/model.md sections 4 and 6): linear
// (constant-strain) triangles on the nodes and triangles of the DEM lattice,
// with row-sum lumped masses, driven by the same explicit integrator through
// latdem::InternalForces. Shaped like a small classic FEM program: setup()
// builds the elements once (shape-function gradients, areas, D), and
// compute() is the per-step internal-force evaluation, element by element,
// matrix-free. assemble_stiffness() is the global K for tests and statics.
//
// Kinematics::small: linear elasticity, f = -K u, W = u^T K u / 2.
// Kinematics::finite: total-Lagrangian St. Venant-Kirchhoff with the same D:
//   F = I + grad u, E = (F^T F - I) / 2 (Voigt, engineering shear 2 E12),
//   S = D E (second Piola-Kirchhoff), P = F S (first Piola-Kirchhoff),
//   f_a = -A s P grad N_a, W = A s E : S / 2.
// Its energy depends on u only through F^T F, so any rigid motion gives zero
// force and energy, as the springs' finite kinematics does.
#include <Eigen/SparseCore>
#include <array>
#include <span>
#include <vector>

#include "latdem/dem/internal_forces.hpp"
#include "latdem/dem/lattice_model.hpp"
#include "latdem/lattice/triangulation.hpp"
#include "latdem/material/material.hpp"
#include "latdem_fem/linear_triangle.hpp"

namespace latdem::fem {

class LinearTriangleModel final : public InternalForces {
 public:
  /// One element per lattice triangle (lattice.triangle_nodes, counter-
  /// clockwise), D = elasticity_matrix(material) (plane stress or plane
  /// strain), thickness s = material.thickness. Throws std::invalid_argument
  /// for a non-positive thickness or a degenerate triangle.
  static LinearTriangleModel setup(const Triangulation& lattice, const Material& material, Kinematics kinematics);

  /// Overwrites f (N) with the internal nodal forces at displacement u (m);
  /// returns the elastic energy (J) when want_energy, 0 otherwise. Allocates
  /// nothing. Throws std::invalid_argument when u or f is not node_count() long.
  double compute(std::span<const Vec2> u, std::span<Vec2> f, bool want_energy) const override;
  /// The same for particles [begin, end) from `elements` (InternalForces::compute_part).
  void compute_part(std::span<const Vec2> u, std::span<Vec2> f, std::span<const std::uint32_t> elements, NodeId begin,
                    NodeId end, std::vector<double>* energy_terms) const override;

  /// Upper bound of lambda_max(M^-1 K), 1/s^2, for the diagonal masses given
  /// (one per node, kg). Node-by-node element bound: for any u,
  ///   u^T K u = sum_e u_e^T K_e u_e <= sum_e lambda_max(K_e) |u_e|^2
  ///           = sum_i |u_i|^2 sum_{e at i} lambda_max(K_e)
  ///          <= max_i [sum_{e at i} lambda_max(K_e) / m_i] * u^T M u,
  /// so the Rayleigh quotient, hence lambda_max(M^-1 K), never exceeds it.
  /// With the lumped masses of lumped_mass() it equals the classical
  /// element-by-element (Irons) bound max_e lambda_max(M_e^-1 K_e) on this
  /// uniform mesh. It is the small-strain K; finite kinematics adds a
  /// geometric stiffness of order stress / E, negligible for an elastic solid.
  [[nodiscard]] double max_frequency_squared_bound(std::span<const double> mass) const override;
  /// The same bound's largest term over the nodes [begin, end) alone: where
  /// this model holds every element of those nodes (an MPI rank's window and
  /// a guard row), the largest of the ranks' own is the whole mesh's, bit for bit.
  [[nodiscard]] double max_frequency_squared_bound(std::span<const double> mass, NodeId begin, NodeId end) const;

  /// Row-sum lumped masses, kg: rho s A / 3 to each node of every element.
  /// Interior nodes get a whole hexagon, rho s sqrt(3)/2 L^2 (Eq. 2), edge
  /// nodes their share: the consistent boundary of docs/model.md section 6.
  [[nodiscard]] std::vector<double> lumped_mass() const;

  /// Global small-strain stiffness, N/m: 2 dof per node (x then y), the sum
  /// of the element matrices K_e = A s B^T D B. Same layout as
  /// latdem::assemble_small_strain_stiffness. For finite kinematics it is the
  /// tangent stiffness at u = 0.
  [[nodiscard]] Eigen::SparseMatrix<double> assemble_stiffness() const;

  [[nodiscard]] std::size_t node_count() const { return node_count_; }
  [[nodiscard]] std::size_t element_count() const { return elements_.size(); }
  [[nodiscard]] Kinematics kinematics() const { return kinematics_; }
  [[nodiscard]] const LinearTriangle& element(std::size_t e) const { return elements_[e]; }
  [[nodiscard]] const std::array<NodeId, 3>& element_nodes(std::size_t e) const { return element_nodes_[e]; }
  /// D in Voigt form, Pa.
  [[nodiscard]] Eigen::Matrix3d elasticity() const { return voigt_elasticity(d_); }
  [[nodiscard]] double thickness() const { return thickness_; }

 private:
  template <Kinematics K, class Subtract>
  double element(std::size_t e, std::span<const Vec2> u, Subtract subtract) const;
  template <Kinematics K>
  double accumulate(std::span<const Vec2> u, std::span<Vec2> f, bool want_energy) const;
  template <Kinematics K>
  void accumulate_part(std::span<const Vec2> u, std::span<Vec2> f, std::span<const std::uint32_t> elements,
                       NodeId begin, NodeId end, std::vector<double>* energy_terms) const;

  std::vector<std::array<NodeId, 3>> element_nodes_;
  std::vector<LinearTriangle> elements_;
  ElasticityMatrix2D d_{};
  double thickness_ = 0.0;  ///< s, m
  double density_ = 0.0;    ///< rho, kg/m^3
  std::size_t node_count_ = 0;
  Kinematics kinematics_ = Kinematics::small;
};

}  // namespace latdem::fem
