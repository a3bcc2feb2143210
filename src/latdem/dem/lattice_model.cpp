#include "latdem/dem/lattice_model.hpp"

#include <fmt/format.h>
#include <cmath>
#include <stdexcept>

#include "latdem/dem/model_window.hpp"
#include "latdem/springs/triangle_springs.hpp"

namespace latdem {
namespace {

/// Unit vectors from a node to its neighbours of higher id: along the row, up-right, up-left.
const Vec2 kLatticeDirections[] = {{1.0, 0.0}, {0.5, 0.8660254037844386}, {-0.5, 0.8660254037844386}};

void check_model_options(const Material& material, const LatticeModelOptions& opt) {
  if (auto why = spring_model_refusal(opt.spring_model, material)) throw std::invalid_argument(*why);
  if (!spring_model_terms(opt.spring_model).finite_kinematics() && opt.kinematics == Kinematics::finite) {
    throw std::invalid_argument(
        "springs.model = \"normal_shear\" is defined for springs.kinematics = \"small\" only: its shear spring is "
        "measured against fixed directions, so under finite rotations it would produce forces from a rigid motion");
  }
}

/// A third of the triangle's mass, rho s A / 3, kg.
double triangle_corner_mass(Vec2 a, Vec2 b, Vec2 c, const Material& material) {
  return 0.5 * std::abs(cross(b - a, c - a)) * material.thickness * material.density / 3.0;
}

/// triangle_springs: each triangle adds M_kk to its edges' springs and keeps
/// its three couplings (triangle_springs.hpp). Springs bordering one
/// triangle (free edges) get one share, interior springs two.
void add_triangle_springs(LatticeModel& model, const std::vector<Vec2>& position,
                          const std::vector<NodeId>& triangle_nodes, const std::vector<SpringId>& triangle_springs,
                          const Material& material) {
  const std::size_t triangles = triangle_nodes.size() / 3;
  model.springs.stiffness_normal.assign(model.springs.size(), 0.0);
  TriangleCouplingTerms& c = model.couplings;
  c.springs = triangle_springs;
  c.coupling.resize(3 * triangles);
  c.edge_stiffness.resize(3 * triangles);
  c.corner_mass.resize(triangles);
  for (std::size_t t = 0; t < triangles; ++t) {
    const Vec2 a = position[triangle_nodes[3 * t]], b = position[triangle_nodes[3 * t + 1]],
               d = position[triangle_nodes[3 * t + 2]];
    const TriangleEdgeStiffness m = triangle_edge_stiffness(a, b, d, material);
    for (std::size_t k = 0; k < 3; ++k) {
      model.springs.stiffness_normal[triangle_springs[3 * t + k]] += m.spring[k];
      c.coupling[3 * t + k] = m.coupling[k];
      c.edge_stiffness[3 * t + k] = m.spring[k];
    }
    c.corner_mass[t] = triangle_corner_mass(a, b, d, material);
  }
}

/// Lumped masses: a third of every triangle a particle belongs to.
std::vector<double> triangle_share_masses(const std::vector<Vec2>& position, const std::vector<NodeId>& triangle_nodes,
                                          const Material& material) {
  std::vector<double> mass(position.size(), 0.0);
  for (std::size_t t = 0; 3 * t < triangle_nodes.size(); ++t) {
    const NodeId a = triangle_nodes[3 * t], b = triangle_nodes[3 * t + 1], c = triangle_nodes[3 * t + 2];
    const double third = triangle_corner_mass(position[a], position[b], position[c], material);
    mass[a] += third;
    mass[b] += third;
    mass[c] += third;
  }
  return mass;
}

LatticeModel triangle_model(const Triangulation& tri, const Material& material, const LatticeModelOptions& opt) {
  LatticeModel model;
  model.kinematics = opt.kinematics;
  model.spring_model = opt.spring_model;
  model.springs.central_law = spring_model_terms(opt.spring_model).central_law;
  model.reference_position = tri.position;
  model.mass = triangle_share_masses(tri.position, tri.triangle_nodes, material);
  model.inverse_mass.resize(model.mass.size());
  for (std::size_t n = 0; n < model.mass.size(); ++n) model.inverse_mass[n] = 1.0 / model.mass[n];
  SpringArrays& s = model.springs;
  s.node_i = tri.spring_i;
  s.node_j = tri.spring_j;
  s.rest_direction.resize(tri.spring_count());
  s.rest_length.resize(tri.spring_count());
  for (std::size_t e = 0; e < tri.spring_count(); ++e) {
    const Vec2 d = tri.position[s.node_j[e]] - tri.position[s.node_i[e]];
    s.rest_length[e] = norm(d);
    s.rest_direction[e] = (1.0 / s.rest_length[e]) * d;
  }
  add_triangle_springs(model, tri.position, tri.triangle_nodes, tri.triangle_springs, material);
  return model;
}

}  // namespace

double particle_mass(double spacing, const Material& material) {
  return hexagon_area(spacing) * material.thickness * material.density;
}

LatticeModel build_lattice_model(const Triangulation& lat, const HexRows& hex, const Material& material,
                                 const LatticeModelOptions& opt) {
  check_model_options(material, opt);
  const std::size_t n_nodes = lat.node_count();
  const std::size_t n_springs = lat.spring_count();
  const double L = hex.geometry.spacing;

  LatticeModel model;
  model.kinematics = opt.kinematics;
  model.spring_model = opt.spring_model;
  model.springs.central_law = spring_model_terms(opt.spring_model).central_law;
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
  if (is_per_triangle(opt.spring_model)) {
    add_triangle_springs(model, lat.position, lat.triangle_nodes, lat.triangle_springs, material);
  }
  model.schedule = band_schedule(lat, hex, rows_per_band_for(hex.geometry.rows, opt.bands));
  return model;
}

LatticeModel build_lattice_model(const Triangulation& tri, const Material& material, const LatticeModelOptions& opt) {
  check_model_options(material, opt);
  if (!is_per_triangle(opt.spring_model)) {
    throw std::invalid_argument(fmt::format(
        "springs.model = \"{}\" is calibrated for the regular lattice's equilateral triangles; on an irregular lattice "
        "use springs.model = \"triangle_springs\"",
        spring_model_name(opt.spring_model)));
  }
  if (const auto lonely = isolated_nodes(tri); !lonely.empty()) {
    throw std::invalid_argument(
        fmt::format("node {} belongs to no triangle: it would have no mass and no spring", lonely.front()));
  }
  LatticeModel model = triangle_model(tri, material, opt);
  // About 64 bands, as on the regular lattice (default_rows_per_band), where
  // the numbering allows: slabs of y for the random lattice.
  model.schedule = band_schedule_by_connectivity(tri.node_count(), tri.spring_i, tri.spring_j, tri.triangle_nodes,
                                                 nodes_per_band_for(tri.node_count(), opt.bands));
  return model;
}

LatticeModel build_lattice_model_part(const TriangulationPart& part, const BandSchedule& whole_schedule,
                                      const Material& material, const LatticeModelOptions& opt) {
  check_model_options(material, opt);
  if (!is_per_triangle(opt.spring_model))
    throw std::invalid_argument("a lattice model part is built per triangle (springs.model = \"triangle_springs\")");
  LatticeModel model = triangle_model(part.lattice, material, opt);
  model.schedule = band_schedule_part(whole_schedule, part.node_begin,
                                      static_cast<NodeId>(part.node_begin + part.lattice.node_count()), part.springs,
                                      part.triangles);
  return model;
}

std::vector<std::uint32_t> triangles_bordering_springs(const std::vector<SpringId>& triangle_edges,
                                                       std::size_t spring_count) {
  std::vector<std::uint32_t> slots(2 * spring_count, kNoTriangle);
  for (std::size_t k = 0; k < triangle_edges.size(); ++k) {
    std::uint32_t* slot = &slots[2 * triangle_edges[k]];
    (slot[0] == kNoTriangle ? slot[0] : slot[1]) = static_cast<std::uint32_t>(k / 3);
  }
  return slots;
}

}  // namespace latdem
