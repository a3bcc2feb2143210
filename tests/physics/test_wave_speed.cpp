// A longitudinal (P) wave in a long strip whose long sides slide on rollers
// (uy = 0: uniaxial strain) travels at c = sqrt(d11 / rho), d11 = E/(1-nu^2)
// of the lattice. One end is pushed at constant velocity v0; behind the front
// u(D, t) = v0 (t - D/c), so the arrival time at distance D is t - u/v0.
#include <gtest/gtest.h>

#include <cmath>

#include "latdem/dem/simulation.hpp"
#include "latdem/dem/stability.hpp"
#include "latdem/springs/spring_stiffness.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

namespace {

struct Arrival {
  double measured;  ///< s
  double expected;  ///< s
};

Arrival p_wave_arrival(SpringModel model_kind, double poisson_ratio, BoundaryTreatment boundary) {
  const int nx = 150, rows = 5;
  const HexLattice lat = test::small_lattice(nx, rows);
  const Material m = test::paper_material(poisson_ratio);
  LatticeModel model = build_lattice_model(lat, m, {model_kind, Kinematics::small, boundary});
  const double v0 = 0.01;  // m/s
  std::vector<RigidWall> walls = {
      {"pusher", edge_nodes(lat, LatticeEdge::left), TimeFunction::ramp(v0, 1.0), std::nullopt},
      {"bottom", edge_nodes(lat, LatticeEdge::bottom), std::nullopt, TimeFunction::constant(0.0)},
      {"top", edge_nodes(lat, LatticeEdge::top), std::nullopt, TimeFunction::constant(0.0)},
  };
  const double dt = 0.3 * critical_time_step(model);
  // Wave speed of the lattice: d11 of the spring model (docs/model.md section 3).
  double d11 = elasticity_matrix(m).d11;
  if (model_kind != SpringModel::normal_shear) {
    const double K = spring_constants(model_kind, m).normal;  // an interior spring's K, either boundary
    d11 = 3 * std::sqrt(3.0) * K / (4 * m.thickness);
  }
  const double c = std::sqrt(d11 / m.density);
  Simulation sim(SimulationSetup{std::move(model), std::move(walls), {}, dt, 0.0});

  // Probe in the middle row, a third of the way along; read it at 2.5 D/c,
  // before the reflection from the far end (due at 5 D/c) comes back.
  const int mid = rows / 2;
  const NodeId probe = lat.row_start[mid] + nx / 3;
  const double D = sim.model().reference_position[probe].x;
  const double t_read = 2.5 * D / c;
  while (sim.time() < t_read) sim.step();
  return {sim.time() - sim.displacement()[probe].x / v0, D / c};
}

}  // namespace

TEST(WaveSpeed, PWaveFrontArrivesAtDistanceOverC) {
  for (auto boundary : {BoundaryTreatment::consistent, BoundaryTreatment::paper}) {
    const Arrival a = p_wave_arrival(SpringModel::k1, 0.33, boundary);
    EXPECT_NEAR(a.measured / a.expected, 1.0, 0.02)
        << "measured " << a.measured << " s, expected " << a.expected << " s";
    RecordProperty(boundary == BoundaryTreatment::paper ? "ratio_paper" : "ratio_consistent",
                   std::to_string(a.measured / a.expected));
  }
}

TEST(WaveSpeed, NormalShearLatticeCarriesTheMaterialsPWaveSpeed) {
  const Arrival a = p_wave_arrival(SpringModel::normal_shear, 0.2, BoundaryTreatment::consistent);
  EXPECT_NEAR(a.measured / a.expected, 1.0, 0.02) << "measured " << a.measured << " s, expected " << a.expected << " s";
}
