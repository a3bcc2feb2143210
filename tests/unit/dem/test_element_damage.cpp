// Softening triangle springs in the triangles' elements (triangle_elements.hpp,
// element_damage.hpp): the reference pass's damaged forces, energy and
// dissipation to round-off, the same bits on any number of threads, in
// small and finite kinematics; and the springs the elements name are every
// spring whose damage can change, so that the damage updated from them
// alone is the update of all springs, bit for bit, step after step, as
// springs start, soften and break.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <random>

#include "latdem/core/threads.hpp"
#include "latdem/dem/force_layout.hpp"
#include "latdem/dem/lattice_forces.hpp"
#include "latdem/dem/triangle_damage.hpp"
#include "latdem/lattice/random_lattice.hpp"
#include "latdem/springs/triangle_springs.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

namespace {

constexpr double kE = 30e9, kStrength = 3e6;

Material concrete() {
  return {kE, 0.2, 2400.0, 0.01, PlaneModel::plane_stress};
}

/// A random lattice of softening triangle springs: strengths spread
/// +-20 % about f_t, a softening length of 3 h_p (so that springs break
/// within a few multiples of the peak strain), Rankine's criterion.
LatticeModel softening_model(Kinematics kinematics, DamageCriterion criterion = DamageCriterion::rankine) {
  LatticeModel m = build_lattice_model(build_random_lattice({0.3, 0.1, 0.0011, 6}), concrete(),
                                       {SpringModel::triangle_springs, kinematics, BoundaryTreatment::consistent});
  const std::size_t n = m.springs.size();
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> spread(0.8, 1.2);
  m.springs.capacity.resize(n);
  for (std::size_t e = 0; e < n; ++e)
    m.springs.capacity[e] = spread(rng) * m.springs.stiffness_normal[e] * m.springs.rest_length[e] * kStrength / kE;
  m.triangle_damage = TriangleDamageLaw{
      SofteningCurveKind::linear, criterion, elasticity_matrix(concrete()), kE, 0.0, kStrength, 1.0, 0.01};
  m.springs.onset_elongation = triangle_spring_onsets(m);
  m.springs.softening_energy.resize(n);
  for (std::size_t e = 0; e < n; ++e)
    m.springs.softening_energy[e] = 1.5 * m.springs.stiffness_normal[e] * std::pow(m.springs.onset_elongation[e], 2);
  return m;
}

/// Uniaxial tension along x of `strain` with a jitter of a third of it over a spacing.
std::vector<Vec2> stretched(const LatticeModel& m, double strain, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-1.0, 1.0);
  std::vector<Vec2> u(m.node_count());
  for (std::size_t k = 0; k < u.size(); ++k) {
    const Vec2 X = m.reference_position[k];
    u[k] = {strain * X.x + 0.3 * strain * 0.0011 * jitter(rng),
            -0.2 * strain * X.y + 0.3 * strain * 0.0011 * jitter(rng)};
  }
  return u;
}

bool same_bits(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  for (std::size_t n = 0; n < a.size(); ++n)
    if (std::bit_cast<std::uint64_t>(a[n].x) != std::bit_cast<std::uint64_t>(b[n].x) ||
        std::bit_cast<std::uint64_t>(a[n].y) != std::bit_cast<std::uint64_t>(b[n].y))
      return false;
  return true;
}

}  // namespace

TEST(ElementDamage, GiveTheReferencePassForcesEnergyAndDissipationOnAnyThreads) {
  // Springs damaged at random (a tenth softening, a fiftieth broken), a
  // last step's scales above them, a drift that led to u: the elements'
  // forces and energy within 1e-13 of the reference pass's, the
  // dissipation within 1e-12 of its, and the same bits on 1, 2 and 3 threads.
  for (const Kinematics kinematics : {Kinematics::small, Kinematics::finite}) {
    SCOPED_TRACE(kinematics == Kinematics::small ? "small" : "finite");
    const LatticeModel model = softening_model(kinematics);
    ASSERT_GE(model.node_count(), kThreadsPayFromParticles);
    const std::size_t springs = model.springs.size();
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    // Peaks past the onsets give the scales (restore); the step before's lie between them and 1.
    std::vector<double> peak(springs, 0.0), onset(springs, 0.0);
    std::vector<std::uint8_t> broken(springs, 0);
    for (std::size_t e = 0; e < springs; ++e) {
      const double x = unit(rng);
      if (x < 0.02) {
        broken[e] = 1;
      } else if (x < 0.12) {
        onset[e] = model.springs.onset_elongation[e];
        peak[e] = onset[e] * (1.0 + 1.5 * unit(rng));
      }
    }
    TriangleDamage damage(model, broken);
    damage.restore(model, peak, onset, broken);
    std::vector<double> before(springs);
    for (std::size_t e = 0; e < springs; ++e) {
      const double s = damage.scale()[e];
      before[e] = s == 1.0 || unit(rng) < 0.3 ? s : s + (1.0 - s) * unit(rng);
    }
    ASSERT_GT(std::count_if(damage.scale().begin(), damage.scale().end(), [](double s) { return s > 0.0 && s < 1.0; }),
              static_cast<std::ptrdiff_t>(springs / 20));
    // Half the peak strain: edges in tension and in compression, damaged and not.
    const std::vector<Vec2> u = stretched(model, 0.5 * kStrength / kE, 3);
    const std::vector<Vec2> drift = test::random_displacement(model.node_count(), 1e-3, 6);
    const double dt = 1e-8;
    const auto state = [&](const TriangleDamage* d) {
      RuptureState r;
      r.capacity = model.springs.capacity;
      r.broken = broken;
      r.drift_velocity = drift;
      r.dt = dt;
      r.tension_scale = damage.scale();
      r.tension_scale_before = before;
      r.damage = d;
      return r;
    };
    std::vector<SpringBreak> no_breaks;
    RuptureState reference = state(nullptr);
    reference.breaks = &no_breaks;
    std::vector<Vec2> f_ref(model.node_count());
    const double energy_ref = compute_lattice_forces(model, u, f_ref, &reference, true);
    ASSERT_GT(std::abs(reference.softening_dissipation), 0.0);
    double scale = 0.0;
    for (const Vec2 x : f_ref) scale = std::max(scale, norm(x));

    const ForceLayout layout = build_force_layout(model, false, true, true);
    ASSERT_FALSE(layout.elements.empty());
    const int threads_before = omp_get_max_threads();
    std::vector<Vec2> first;
    double first_energy = 0.0, first_dissipation = 0.0;
    for (const int threads : {1, 2, 3}) {
      omp_set_num_threads(threads);
      ForceWorkspace workspace;
      RuptureState r = state(&damage);
      r.breaks = &no_breaks;
      std::vector<Vec2> f(model.node_count());
      const double energy = compute_lattice_forces(model, u, f, &r, true, &workspace, &layout);
      for (std::size_t n = 0; n < f.size(); ++n) {
        ASSERT_NEAR(f[n].x, f_ref[n].x, 1e-13 * scale) << n;
        ASSERT_NEAR(f[n].y, f_ref[n].y, 1e-13 * scale) << n;
      }
      EXPECT_NEAR(energy, energy_ref, 1e-13 * energy_ref);
      EXPECT_NEAR(r.softening_dissipation, reference.softening_dissipation,
                  1e-12 * std::abs(reference.softening_dissipation));
      EXPECT_TRUE(no_breaks.empty());  // the damage update breaks springs, not the pass
      if (first.empty()) {
        first = f;
        first_energy = energy;
        first_dissipation = r.softening_dissipation;
        continue;
      }
      EXPECT_TRUE(same_bits(f, first)) << threads << " threads";
      EXPECT_EQ(std::bit_cast<std::uint64_t>(energy), std::bit_cast<std::uint64_t>(first_energy));
      EXPECT_EQ(std::bit_cast<std::uint64_t>(r.softening_dissipation), std::bit_cast<std::uint64_t>(first_dissipation));
    }
    omp_set_num_threads(threads_before);
  }
}

namespace {

/// The elements' pass at u with `named`'s damage, then named's update from
/// the springs the pass named; returns how many names it gave.
std::size_t update_from_names(const LatticeModel& model, const ForceLayout& layout, std::span<const Vec2> u,
                              TriangleDamage& named, std::vector<std::uint8_t>& broken,
                              std::vector<SpringBreak>& breaks, ForceWorkspace& workspace) {
  std::vector<Vec2> f(model.node_count());
  RuptureState r;
  r.capacity = model.springs.capacity;
  r.broken = broken;
  r.breaks = &breaks;
  r.tension_scale = named.scale();
  r.tension_scale_before = named.scale_before();
  r.damage = &named;
  compute_lattice_forces(model, u, f, &r, false, &workspace, &layout);
  EXPECT_TRUE(workspace.damage_named);
  std::size_t names = 0;
  for (const auto& list : workspace.element_candidates) names += list.size();
  named.update_named(model, u, broken, breaks, workspace.element_candidates);
  return names;
}

}  // namespace

TEST(ElementDamage, NameEverySpringWhoseDamageChangesSoThatTheirUpdateIsTheWholeOne) {
  // A tension growing to three times the peak strain over 40 updates, a
  // new jitter each: one damage updated over all springs, another from
  // the springs the elements' pass at the same u named (after its copy of
  // the damage followed the last update's changes). Every scale, peak,
  // flag and break the same, to the bit, while most springs soften and a
  // third break; far below the peak, few names.
  for (const DamageCriterion criterion : {DamageCriterion::rankine, DamageCriterion::energy}) {
    SCOPED_TRACE(criterion == DamageCriterion::rankine ? "rankine" : "energy");
    const LatticeModel model = softening_model(Kinematics::small, criterion);
    const std::size_t springs = model.springs.size();
    const ForceLayout layout = build_force_layout(model, false, true, true);
    std::vector<std::uint8_t> broken_all(springs, 0), broken_named(springs, 0);
    TriangleDamage all(model, broken_all), named(model, broken_named);
    std::vector<SpringBreak> breaks_all, breaks_named;
    ForceWorkspace workspace;
    std::size_t most_softening = 0, most_named = 0;
    for (int step = 1; step <= 40; ++step) {
      const std::vector<Vec2> u = stretched(model, 3.0 * kStrength / kE * step / 40.0, 100 + step);
      const std::size_t names = update_from_names(model, layout, u, named, broken_named, breaks_named, workspace);
      all.update(model, u, broken_all, breaks_all, 1);
      most_named = std::max(most_named, names);
      // Far below the peak strain (at most 0.45 of it, 1.6 times that
      // locally) the names are few: the test is not every spring.
      if (step <= 6) EXPECT_LT(names, springs / 200) << "step " << step;
      for (std::size_t e = 0; e < springs; ++e) {
        ASSERT_EQ(std::bit_cast<std::uint64_t>(named.scale()[e]), std::bit_cast<std::uint64_t>(all.scale()[e]))
            << "step " << step << ", spring " << e;
        ASSERT_EQ(std::bit_cast<std::uint64_t>(named.peak()[e]), std::bit_cast<std::uint64_t>(all.peak()[e]));
        ASSERT_EQ(broken_named[e], broken_all[e]);
      }
      most_softening = std::max<std::size_t>(
          most_softening,
          std::count_if(all.scale().begin(), all.scale().end(), [](double s) { return s > 0.0 && s < 1.0; }));
    }
    ASSERT_EQ(breaks_named.size(), breaks_all.size());
    for (std::size_t k = 0; k < breaks_all.size(); ++k) {
      EXPECT_EQ(breaks_named[k].spring, breaks_all[k].spring);
      EXPECT_EQ(std::bit_cast<std::uint64_t>(breaks_named[k].force), std::bit_cast<std::uint64_t>(breaks_all[k].force));
    }
    EXPECT_GT(most_softening, springs / 20);
    EXPECT_GT(breaks_all.size(), springs / 100);
    std::printf("[ info ] %zu springs: at most %zu softening, %zu broken, at most %zu names a step\n", springs,
                most_softening, breaks_all.size(), most_named);
  }
}

TEST(ElementDamage, OverProcessesTheNamedOwnSpringsGiveTheUpdateOfAllOwnSprings) {
  // A process's damage updates its own springs alone (set_own_springs: the
  // middle third here, as a rank's slab), the others' scales coming from
  // their processes (none here: they stay intact in both). From the names,
  // it updates the named springs among its own: the same scales, peaks,
  // flags and breaks, to the bit, as its update of all its own springs,
  // and nothing outside them changes.
  const LatticeModel model = softening_model(Kinematics::small, DamageCriterion::rankine);
  const std::size_t springs = model.springs.size(), first = springs / 3, last = 2 * springs / 3;
  const ForceLayout layout = build_force_layout(model, false, true, true);
  std::vector<std::uint8_t> broken_all(springs, 0), broken_named(springs, 0);
  TriangleDamage all(model, broken_all), named(model, broken_named);
  all.set_own_springs(model, first, last);
  named.set_own_springs(model, first, last);
  std::vector<SpringBreak> breaks_all, breaks_named;
  ForceWorkspace workspace;
  for (int step = 1; step <= 40; ++step) {
    const std::vector<Vec2> u = stretched(model, 3.0 * kStrength / kE * step / 40.0, 300 + step);
    update_from_names(model, layout, u, named, broken_named, breaks_named, workspace);
    all.update(model, u, broken_all, breaks_all, 1);
    for (std::size_t e = 0; e < springs; ++e) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(named.scale()[e]), std::bit_cast<std::uint64_t>(all.scale()[e]))
          << "step " << step << ", spring " << e;
      ASSERT_EQ(std::bit_cast<std::uint64_t>(named.peak()[e]), std::bit_cast<std::uint64_t>(all.peak()[e]));
      ASSERT_EQ(broken_named[e], broken_all[e]);
      if (e < first || e >= last) ASSERT_EQ(named.scale()[e], 1.0) << "spring " << e << " is another process's";
    }
  }
  ASSERT_EQ(breaks_named.size(), breaks_all.size());
  EXPECT_GT(breaks_all.size(), springs / 300);
  for (std::size_t k = 0; k < breaks_all.size(); ++k) {
    EXPECT_EQ(breaks_named[k].spring, breaks_all[k].spring);
    EXPECT_GE(breaks_all[k].spring, first);
    EXPECT_LT(breaks_all[k].spring, last);
  }
}
