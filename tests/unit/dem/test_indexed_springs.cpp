// The indexed force pass of irregular lattices (indexed_springs.hpp): every
// spring once in its band's slot groups, and forces, breaks and energy
// those of a straightforward scalar implementation of the same arithmetic
// (each spring's K h, then the couplings of the inside triangles, then
// those of the crossing ones, then f_i += N e, f_j -= N e in scatter order),
// to the bit; close to the one-spring-at-a-time reference (spring pass,
// then coupling pass); and the Simulation takes it on a random lattice
// where the triangles' elements do not fit, and keeps the runs on the
// regular one.
#include <gtest/gtest.h>

#include <omp.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "latdem/dem/coupling_forces.hpp"
#include "latdem/dem/lattice_forces.hpp"
#include "latdem/dem/linear_statics.hpp"
#include "latdem/dem/simulation.hpp"
#include "latdem/dem/spring_forces.hpp"
#include "latdem/dem/stability.hpp"
#include "latdem/lattice/random_lattice.hpp"
#include "latdem/springs/spring_laws.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

namespace {

LatticeModel random_model(Kinematics kinematics, double length = 0.3, double height = 0.08, double spacing = 0.004) {
  const Triangulation t = build_random_lattice({length, height, spacing, 3});
  return build_lattice_model(t, test::paper_material(0.3),
                             {SpringModel::triangle_springs, kinematics, BoundaryTreatment::consistent});
}

/// A model with its indexed springs (as the Simulation lays them out).
struct IndexedModel : LatticeModel {
  ForceLayout layout;
  [[nodiscard]] const IndexedSprings& indexed() const { return layout.indexed; }
};
IndexedModel indexed_model(LatticeModel m) {
  IndexedModel r{std::move(m), {}};
  r.layout.indexed = build_indexed_springs(r.springs, r.couplings, r.schedule, r.kinematics);
  return r;
}

/// The scalar implementation of the indexed pass's arithmetic, spring by
/// spring and triangle by triangle, from the SpringArrays and couplings in
/// the slot order and slot groups of `m.indexed()`. Returns the breaks in spring order.
struct Reference {
  std::vector<Vec2> f;
  std::vector<SpringBreak> breaks;
  double energy = 0.0;
};

Reference reference_pass(const IndexedModel& m, std::span<const Vec2> u, std::vector<std::uint8_t>* broken,
                         std::span<const Vec2> v, double dt) {
  const IndexedSprings& I = m.indexed();
  const SpringArrays& s = m.springs;
  Reference r;
  r.f.assign(m.node_count(), {});
  std::vector<double> h(s.size()), N(s.size());
  std::vector<Vec2> dir(s.size());
  const auto deformation = [&](SpringId e, Vec2 du, Vec2& direction) {
    const Vec2 n0 = s.rest_direction[e];
    if (m.kinematics == Kinematics::small) {
      direction = n0;
      return dot(n0, du);
    }
    const double L = s.rest_length[e];
    const Vec2 d = L * n0 + du;
    const double len = norm(d);
    direction = (1.0 / len) * d;
    return len - L;
  };
  for (std::size_t k = 0; k < I.slots(); ++k) {
    const SpringId e = I.spring_of_slot[k];
    const NodeId i = s.node_i[e], j = s.node_j[e];
    h[e] = deformation(e, u[j] - u[i], dir[e]);
    const double K = s.stiffness_normal[e];
    N[e] = K * h[e];
    if (broken != nullptr) {
      if ((*broken)[e] == 0 && TensileRupture{s.capacity[e]}.breaks(K * h[e])) {
        Vec2 unused;
        const Vec2 du_before = (u[j] - dt * v[j]) - (u[i] - dt * v[i]);
        r.breaks.push_back({0.0, e, K * h[e], released_energy(K, deformation(e, du_before, unused), h[e])});
        (*broken)[e] = 1;
      }
      if ((*broken)[e] != 0) N[e] = h[e] <= 0.0 ? K * h[e] : 0.0;  // re-contact: compression only
    }
    r.energy +=
        broken != nullptr && (*broken)[e] != 0 ? (h[e] <= 0.0 ? 0.5 * K * h[e] * h[e] : 0.0) : 0.5 * K * h[e] * h[e];
  }
  // Inside triangles of every band, then the crossing ones.
  for (const bool crossing : {false, true}) {
    for (std::size_t b = 0; b < I.bands(); ++b) {
      const std::size_t t0 = crossing ? I.triangle_crossing[b] : I.triangle_begin[b];
      const std::size_t t1 = crossing ? I.triangle_begin[b + 1] : I.triangle_crossing[b];
      const std::size_t first = crossing ? I.deferred_begin[b] : I.band_begin[b];
      for (std::size_t t = t0; t < t1; ++t) {
        SpringId e[3];
        for (int k = 0; k < 3; ++k) e[k] = I.spring_of_slot[first + I.triangle_edges[3 * t + k]];
        if (broken != nullptr && ((*broken)[e[0]] | (*broken)[e[1]] | (*broken)[e[2]]) != 0) continue;
        const double m01 = I.coupling[3 * t], m12 = I.coupling[3 * t + 1], m20 = I.coupling[3 * t + 2];
        N[e[0]] += m01 * h[e[1]] + m20 * h[e[2]];
        N[e[1]] += m01 * h[e[0]] + m12 * h[e[2]];
        N[e[2]] += m12 * h[e[1]] + m20 * h[e[0]];
        r.energy += m01 * h[e[0]] * h[e[1]] + m12 * h[e[1]] * h[e[2]] + m20 * h[e[2]] * h[e[0]];
      }
    }
  }
  // Scatter: every band's springs no crossing triangle touches, then every boundary's region.
  const auto scatter = [&](std::size_t k0, std::size_t k1) {
    for (std::size_t k = k0; k < k1; ++k) {
      const SpringId e = I.spring_of_slot[k];
      const Vec2 F = N[e] * dir[e];
      r.f[s.node_i[e]] += F;
      r.f[s.node_j[e]] -= F;
    }
  };
  for (std::size_t b = 0; b < I.bands(); ++b) scatter(I.inside_begin[b], I.deferred_begin[b]);
  for (std::size_t b = 0; b + 1 < I.bands(); ++b) scatter(I.deferred_begin[b], I.inside_begin[b + 1]);
  std::sort(r.breaks.begin(), r.breaks.end(), [](const auto& a, const auto& b) { return a.spring < b.spring; });
  return r;
}

void expect_bitwise(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t n = 0; n < a.size(); ++n) {
    ASSERT_EQ(a[n].x, b[n].x) << n;
    ASSERT_EQ(a[n].y, b[n].y) << n;
  }
}

double max_norm(const std::vector<Vec2>& f) {
  double m = 0.0;
  for (Vec2 x : f) m = std::max(m, norm(x));
  return m;
}

}  // namespace

TEST(IndexedSprings, HoldEverySpringOnceInItsBandsSlotGroups) {
  const IndexedModel m = indexed_model(random_model(Kinematics::finite));
  const IndexedSprings& I = m.indexed();
  ASSERT_GE(I.bands(), 4u);
  ASSERT_EQ(I.slots(), m.springs.size());
  std::vector<int> seen(m.springs.size(), 0);
  const auto band_of = [&](NodeId n) {
    return static_cast<std::size_t>(std::upper_bound(m.schedule.node_begin.begin(), m.schedule.node_begin.end(), n) -
                                    m.schedule.node_begin.begin()) -
           1;
  };
  std::vector<int> in_crossing_triangle(m.springs.size(), 0);
  for (std::size_t b = 0; b < I.bands(); ++b) {
    for (std::size_t t = I.triangle_crossing[b]; t < I.triangle_begin[b + 1]; ++t) {
      for (int k = 0; k < 3; ++k)
        in_crossing_triangle[I.spring_of_slot[I.deferred_begin[b] + I.triangle_edges[3 * t + k]]] = 1;
    }
  }
  for (std::size_t b = 0; b < I.bands(); ++b) {
    ASSERT_LE(I.band_begin[b], I.inside_begin[b]);
    ASSERT_LE(I.inside_begin[b], I.deferred_begin[b]);
    ASSERT_LE(I.deferred_begin[b], I.crossing_begin[b]);
    ASSERT_LE(I.crossing_begin[b], I.band_begin[b + 1]);
    for (std::size_t k = I.band_begin[b]; k < I.band_begin[b + 1]; ++k) {
      const SpringId e = I.spring_of_slot[k];
      ++seen[e];
      EXPECT_EQ(I.node_i[k], m.springs.node_i[e]);
      EXPECT_EQ(I.node_j[k], m.springs.node_j[e]);
      EXPECT_EQ(I.stiffness_normal[k], m.springs.stiffness_normal[e]);
      EXPECT_EQ(band_of(m.springs.node_i[e]), b);
      const bool crosses = band_of(m.springs.node_j[e]) == b + 1;
      EXPECT_EQ(crosses, k >= I.crossing_begin[b]) << k;
      // A (no crossing triangle) exactly where the spring is in none.
      const bool in_a = k >= I.inside_begin[b] && k < I.deferred_begin[b];
      if (!crosses) EXPECT_EQ(in_a, in_crossing_triangle[e] == 0) << k;
      // Within a group, in spring id order (so sorted by node i).
      const bool group_start =
          k == I.band_begin[b] || k == I.inside_begin[b] || k == I.deferred_begin[b] || k == I.crossing_begin[b];
      if (!group_start) EXPECT_LT(I.spring_of_slot[k - 1], e);
    }
  }
  EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int c) { return c == 1; }));
  EXPECT_EQ(I.coupling.size(), m.couplings.coupling.size());
}

// The scatter rows add each spring's F to its node i and -F to its node j
// exactly once, in the pass that completes the spring (A(b) in inside(b),
// the region in crossing(b)), each node's in slot order, padded only with
// the -0.0 pair after the pass's slots.
TEST(IndexedSprings, ScatterRowsAddEachSpringEndOnceInSlotOrder) {
  const IndexedModel m = indexed_model(random_model(Kinematics::small));
  const IndexedSprings& I = m.indexed();
  ASSERT_EQ(I.row_begin.size(), 2 * I.bands() + 1);
  ASSERT_EQ(I.scatter_entry.size(), kScatterWidth * I.scatter_node.size());
  std::vector<int> ends(2 * I.slots(), 0);
  for (std::size_t pass = 0; pass < 2 * I.bands(); ++pass) {
    const std::size_t b = pass / 2;
    const bool crossing = pass % 2 == 1;
    // v2 index of slot s0's F in the pass's scratch, the pad's, and the slots.
    const std::size_t s0 = crossing ? I.deferred_begin[b] : I.inside_begin[b];
    const std::size_t s1 =
        crossing ? (b + 1 < I.bands() ? I.inside_begin[b + 1] : I.deferred_begin[b]) : I.deferred_begin[b];
    const std::size_t first = crossing ? 2 * I.region_offset[b] : 2 * (I.inside_begin[b] - I.band_begin[b]);
    const std::size_t pad = crossing ? 2 * I.region_slots : 2 * I.max_inside_slots;
    NodeId last_node = 0;
    std::size_t last_entry = 0;  // of last_node
    for (std::size_t row = I.row_begin[pass]; row < I.row_begin[pass + 1]; ++row) {
      const NodeId n = I.scatter_node[row];
      if (row > I.row_begin[pass]) ASSERT_LE(last_node, n) << "rows in node order";
      const bool continues = row > I.row_begin[pass] && n == last_node;
      bool padded = false;
      for (std::size_t w = 0; w < kScatterWidth; ++w) {
        const std::size_t v = I.scatter_entry[kScatterWidth * row + w];
        if (v == pad) {
          padded = true;
          continue;
        }
        ASSERT_FALSE(padded) << "a pad only after the row's entries";
        ASSERT_GE(v, first);
        const std::size_t slot = s0 + (v - first) / 2, end = (v - first) % 2;
        ASSERT_LT(slot, s1) << "an entry of another pass";
        EXPECT_EQ(end == 0 ? I.node_i[slot] : I.node_j[slot], n);
        if (continues || w > 0) EXPECT_LT(last_entry, v) << "slot order within a node";
        ++ends[2 * slot + end];
        last_entry = v;
      }
      last_node = n;
    }
  }
  EXPECT_TRUE(std::all_of(ends.begin(), ends.end(), [](int c) { return c == 1; }));
}

// A scratch the pass cannot trust (not reserved, so no -0.0 pad) is refused.
TEST(IndexedSprings, RefuseAScratchWithoutItsPad) {
  const IndexedModel m = indexed_model(random_model(Kinematics::small));
  std::vector<Vec2> u(m.node_count()), f(m.node_count());
  IndexedScratch local, regions;
  local.reserve(m.indexed().max_inside_slots);
  regions.reserve(m.indexed().region_slots);
  EXPECT_NO_THROW(add_indexed_inside(m.indexed(), u, f, nullptr, 0, local, regions, false));
  local.force[4 * m.indexed().max_inside_slots] = 0.0;  // +0.0: x + 0.0 turns -0.0 into +0.0
  EXPECT_THROW(add_indexed_inside(m.indexed(), u, f, nullptr, 0, local, regions, false), std::invalid_argument);
}

TEST(IndexedSprings, PassIsBitwiseTheScalarReferenceWithAndWithoutRupture) {
  for (const Kinematics kinematics : {Kinematics::small, Kinematics::finite}) {
    LatticeModel built = random_model(kinematics);
    // Capacities that a random field breaks some of; some springs broken before.
    std::mt19937 gen(3);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    const double amplitude = 2e-4;  // 5 % of the spacing: finite kinematics is really nonlinear
    built.springs.capacity.resize(built.springs.size());
    for (std::size_t e = 0; e < built.springs.size(); ++e)
      built.springs.capacity[e] = built.springs.stiffness_normal[e] * amplitude * (0.8 + 2.0 * uni(gen));
    const IndexedModel m = indexed_model(std::move(built));
    const auto u = test::random_displacement(m.node_count(), amplitude, 11);
    const auto v = test::random_displacement(m.node_count(), 1.0, 12);
    for (const bool rupture : {false, true}) {
      std::vector<std::uint8_t> broken(m.springs.size(), 0), broken_ref;
      for (std::size_t e = 0; e < broken.size(); e += 17) broken[e] = 1;
      broken_ref = broken;
      for (int threads : {1, 2, 3}) {
        omp_set_num_threads(threads);
        std::vector<std::uint8_t> state = broken;
        std::vector<SpringBreak> breaks;
        RuptureState rs{m.springs.capacity, state, &breaks, v, 1e-6};
        std::vector<Vec2> f(m.node_count());
        ForceWorkspace ws;
        const double energy = compute_lattice_forces(m, u, f, rupture ? &rs : nullptr, true, &ws, &m.layout);
        std::vector<std::uint8_t> state_ref = broken_ref;
        const Reference ref = reference_pass(m, u, rupture ? &state_ref : nullptr, v, 1e-6);
        expect_bitwise(f, ref.f);
        EXPECT_NEAR(energy, ref.energy, 1e-12 * std::abs(ref.energy));
        if (rupture) {
          EXPECT_GT(breaks.size(), m.springs.size() / 50);
          EXPECT_EQ(state, state_ref);
          ASSERT_EQ(breaks.size(), ref.breaks.size());
          for (std::size_t k = 0; k < breaks.size(); ++k) {
            EXPECT_EQ(breaks[k].spring, ref.breaks[k].spring);
            EXPECT_EQ(breaks[k].force, ref.breaks[k].force);
            EXPECT_EQ(breaks[k].energy, ref.breaks[k].energy);
          }
          // A second pass sees the new breaks (and the workspace's per-slot copy of them).
          std::vector<Vec2> f2(m.node_count());
          compute_lattice_forces(m, u, f2, &rs, false, &ws, &m.layout);
          const Reference ref2 = reference_pass(m, u, &state_ref, v, 1e-6);
          expect_bitwise(f2, ref2.f);
          EXPECT_TRUE(ref2.breaks.empty());
        }
      }
      omp_set_num_threads(1);
    }
  }
}

TEST(IndexedSprings, GiveTheForcesAndEnergyOfTheSpringAndCouplingReferencePasses) {
  for (const Kinematics kinematics : {Kinematics::small, Kinematics::finite}) {
    const IndexedModel m = indexed_model(random_model(kinematics));
    const auto u = test::random_displacement(m.node_count(), 2e-4, 7);
    std::vector<Vec2> f(m.node_count()), f_ref(m.node_count());
    const double energy = compute_lattice_forces(m, u, f, nullptr, true, nullptr, &m.layout);
    // One spring at a time, then the couplings as coupling_forces.cpp computes them.
    double energy_ref = compute_spring_forces_and_energy(m.springs, m.kinematics, u, f_ref);
    energy_ref +=
        add_coupling_forces_range(m.couplings, m.springs, m.kinematics, u, f_ref, {}, 0, m.couplings.size(), true);
    const double scale = max_norm(f_ref);
    for (std::size_t n = 0; n < f.size(); ++n) {
      ASSERT_NEAR(f[n].x, f_ref[n].x, 1e-12 * scale) << n;
      ASSERT_NEAR(f[n].y, f_ref[n].y, 1e-12 * scale) << n;
    }
    EXPECT_NEAR(energy, energy_ref, 1e-12 * energy_ref);
    EXPECT_NEAR(lattice_elastic_energy(m, u), energy, 1e-12 * energy);
  }
}

TEST(IndexedSprings, TheSimulationTakesTheElementsForTriangleSpringsAndThemWhereTheElementsDoNotFit) {
  // triangle_springs without softening, on any lattice, in either
  // kinematics, brittle or unbreakable: the triangles' elements
  // (triangle_elements.hpp), breakable where springs can break; where a
  // spring's K is not its triangles' shares, the indexed pass on a random
  // lattice. Central springs on the regular lattice: runs.
  for (const bool breaking : {false, true}) {
    for (const Kinematics kinematics : {Kinematics::small, Kinematics::finite}) {
      SCOPED_TRACE(testing::Message() << (breaking ? "breaking" : "elastic") << ", "
                                      << (kinematics == Kinematics::small ? "small" : "finite"));
      SimulationSetup random;
      random.model = random_model(kinematics);
      if (breaking) random.model.springs.capacity.assign(random.model.springs.size(), 1e9);
      random.dt = 1e-7;
      const Simulation on_random(std::move(random));
      EXPECT_TRUE(on_random.layout().indexed.empty());
      ASSERT_FALSE(on_random.layout().elements.empty());
      EXPECT_EQ(on_random.layout().elements.front().breakable(), breaking);
      EXPECT_EQ(on_random.layout().elements.front().kinematics, kinematics);
      EXPECT_TRUE(on_random.layout().runs.empty());

      // A spring stiffened apart from its triangles' shares: the indexed pass.
      SimulationSetup stiffened;
      stiffened.model = random_model(kinematics);
      stiffened.model.springs.stiffness_normal[5] *= 2.0;
      if (breaking) stiffened.model.springs.capacity.assign(stiffened.model.springs.size(), 1e9);
      stiffened.dt = 1e-7;
      const Simulation on_stiffened(std::move(stiffened));
      EXPECT_FALSE(on_stiffened.layout().indexed.empty());
      EXPECT_TRUE(on_stiffened.layout().elements.empty() && on_stiffened.layout().runs.empty());
    }
  }

  for (const SpringModel law : {SpringModel::triangle_springs, SpringModel::k1}) {
    SimulationSetup hex;
    hex.model = build_lattice_model(test::small_lattice(60, 23), test::paper_material(0.25),
                                    {law, Kinematics::finite, BoundaryTreatment::consistent});
    hex.dt = 1e-7;
    const Simulation on_hex(std::move(hex));
    EXPECT_TRUE(on_hex.layout().indexed.empty());
    EXPECT_EQ(on_hex.layout().runs.empty(), law == SpringModel::triangle_springs);
    EXPECT_EQ(on_hex.layout().elements.empty(), law == SpringModel::k1);
  }
}

TEST(IndexedSprings, AnUndampedRandomLatticeKeepsItsEnergy) {
  // A free random plate released from rest in the shape of its lowest
  // elastic mode (as VelocityVerlet.UndampedFreeVibrationKeepsItsEnergyOver1e5Steps
  // does on the regular lattice), at 4.6 % of the stability bound.
  for (const Kinematics kinematics : {Kinematics::small, Kinematics::finite}) {
    LatticeModel model = random_model(kinematics, 0.12, 0.03, 0.004);
    const double dt = 0.046 * critical_time_step(model);
    const auto n = static_cast<Eigen::Index>(model.node_count());
    const Eigen::MatrixXd K = Eigen::MatrixXd(assemble_small_strain_stiffness(model));
    Eigen::VectorXd inv_sqrt_m(2 * n);
    for (Eigen::Index k = 0; k < n; ++k) inv_sqrt_m[2 * k] = inv_sqrt_m[2 * k + 1] = 1.0 / std::sqrt(model.mass[k]);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> modes(inv_sqrt_m.asDiagonal() * K * inv_sqrt_m.asDiagonal());
    const Eigen::VectorXd shape = inv_sqrt_m.asDiagonal() * modes.eigenvectors().col(3);  // 0-2: rigid motions
    const double scale = 1e-5 / shape.cwiseAbs().maxCoeff();
    Simulation sim(SimulationSetup{std::move(model), {}, {}, dt, 0.0});
    // The triangles' elements, in either kinematics.
    ASSERT_FALSE(sim.layout().elements.empty());
    auto u = sim.mutable_displacement();
    for (Eigen::Index k = 0; k < n; ++k) u[k] = {scale * shape[2 * k], scale * shape[2 * k + 1]};
    sim.refresh();
    const double e0 = sim.kinetic_energy() + sim.elastic_energy();
    double worst = 0.0;
    for (int s = 1; s <= 20000; ++s) {
      sim.step(s % 100 == 0);
      if (s % 100 == 0) worst = std::max(worst, std::abs(sim.kinetic_energy() + sim.elastic_energy() - e0) / e0);
    }
    EXPECT_LT(worst, 1e-6);
    EXPECT_GT(sim.kinetic_energy(), 1e-3 * e0);  // it really vibrated
  }
}
