#include "latdem/dem/lattice_model.hpp"

#include <cmath>
#include <stdexcept>

namespace latdem {
namespace {

/// Unit vectors from a node to its neighbours of higher id: along the row, up-right, up-left.
const Vec2 kLatticeDirections[] = {{1.0, 0.0}, {0.5, 0.8660254037844386}, {-0.5, 0.8660254037844386}};

}  // namespace

double particle_mass(double spacing, const Material& material) {
  return hexagon_area(spacing) * material.thickness * material.density;
}

LatticeModel build_lattice_model(const HexLattice& lat, const Material& material, const LatticeModelOptions& opt) {
  if (auto why = spring_model_refusal(opt.spring_model, material)) throw std::invalid_argument(*why);
  if (opt.spring_model == SpringModel::normal_shear && opt.kinematics == Kinematics::finite) {
    throw std::invalid_argument(
        "springs.model = \"normal_shear\" is defined for springs.kinematics = \"small\" only: its shear spring is "
        "measured against fixed directions, so under finite rotations it would produce forces from a rigid motion");
  }
  const std::size_t n_nodes = lat.node_count();
  const std::size_t n_springs = lat.spring_count();
  const double L = lat.geometry.spacing;

  LatticeModel model;
  model.kinematics = opt.kinematics;
  model.reference_position = lat.position;

  if (opt.boundary == BoundaryTreatment::paper) {
    model.mass.assign(n_nodes, particle_mass(L, material));
  } else {
    // A third of every triangle a particle belongs to: interior particles get
    // six thirds, i.e. a whole hexagon (Eq. 2); edge particles less.
    model.mass.assign(n_nodes, 0.0);
    const double third = lattice_triangle_area(L) * material.thickness * material.density / 3.0;
    for (NodeId node : lat.triangle_nodes) model.mass[node] += third;
  }
  model.inverse_mass.resize(n_nodes);
  for (std::size_t n = 0; n < n_nodes; ++n) model.inverse_mass[n] = 1.0 / model.mass[n];

  const SpringConstants k = spring_constants(opt.spring_model, material);
  SpringArrays& s = model.springs;
  s.node_i = lat.spring_i;
  s.node_j = lat.spring_j;
  s.rest_direction.resize(n_springs);
  s.rest_length.resize(n_springs);
  s.stiffness_normal.resize(n_springs);
  if (k.shear != 0.0) s.stiffness_shear.resize(n_springs);
  for (std::size_t e = 0; e < n_springs; ++e) {
    const Vec2 d = lat.position[s.node_j[e]] - lat.position[s.node_i[e]];
    const double len = norm(d);
    s.rest_length[e] = len;
    s.rest_direction[e] = (1.0 / len) * d;
    // The positions carry round-off of a few ulps; the lattice's springs have
    // exactly L and one of three directions. Using those makes every spring
    // of a row direction bitwise alike, which lets the force pass treat a
    // row as one run (spring_runs.hpp).
    for (const Vec2 exact : kLatticeDirections) {
      if (std::abs(len - L) <= 1e-9 * L && norm(s.rest_direction[e] - exact) <= 1e-9) {
        s.rest_length[e] = L;
        s.rest_direction[e] = exact;
      }
    }
    // Each bordering triangle owns half of an interior spring.
    const double share = opt.boundary == BoundaryTreatment::paper ? 1.0 : 0.5 * lat.spring_triangles[e];
    s.stiffness_normal[e] = share * k.normal;
    if (s.has_shear()) s.stiffness_shear[e] = share * k.shear;
  }
  if (k.area != 0.0) {
    TriangleAreaTerms& a = model.area;
    a.nodes = lat.triangle_nodes;
    a.springs = lat.triangle_springs;
    a.rest_area.resize(lat.triangle_count());
    a.stiffness.assign(lat.triangle_count(), k.area);
    for (std::size_t t = 0; t < lat.triangle_count(); ++t) {
      const Vec2 p0 = lat.position[a.nodes[3 * t]], p1 = lat.position[a.nodes[3 * t + 1]],
                 p2 = lat.position[a.nodes[3 * t + 2]];
      a.rest_area[t] = 0.5 * cross(p1 - p0, p2 - p0);
    }
  }
  model.schedule = band_schedule(lat, default_rows_per_band(lat.geometry.rows));
  return model;
}

}  // namespace latdem
