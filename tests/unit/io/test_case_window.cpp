// The window build (build_case_window) as a specification: P ranks, each
// building only its rows, hold between them exactly the case one process
// builds. The ranks here are threads meeting at a barrier for each of the
// build's reductions, so the test needs no MPI and runs under the sanitizers.
#include <gtest/gtest.h>

#include <algorithm>
#include <barrier>
#include <fstream>
#include <limits>
#include <set>
#include <string>
#include <thread>

#include "latdem/dem/model_window.hpp"
#include "latdem_fem/fem_model.hpp"
#include "latdem_io/case/case_error.hpp"
#include "latdem_io/setup/case_setup.hpp"
#include "latdem_io/setup/memory_estimate.hpp"
#include "latdem_io/setup/rank_holdings.hpp"
#include "support/same_model.hpp"

using namespace latdem;
using namespace latdem::io;

namespace {

const std::string kPlate = std::string(LATDEM_SOURCE_DIR) + "/cases/plate-elastic.toml";
const std::string kRandomPlate = std::string(LATDEM_SOURCE_DIR) + "/cases/plate-elastic-random.toml";
const std::string kGriffith = std::string(LATDEM_SOURCE_DIR) + "/cases/griffith-centre-crack.toml";
const std::string kPlateWithHole = std::string(LATDEM_SOURCE_DIR) + "/cases/plate-with-hole.toml";

/// Reductions over `ranks` threads: each writes its value, all meet, each
/// reads every value, all meet again before the next.
class ThreadRanks {
 public:
  explicit ThreadRanks(int ranks) : ranks_(ranks), meet_(ranks), numbers_(ranks), texts_(ranks), spans_(ranks) {}

  RankReductions of(int rank) {
    RankReductions r;
    r.rank = rank;
    r.ranks = ranks_;
    r.max = [this, rank](double mine) {
      double out = -std::numeric_limits<double>::infinity();
      exchange(rank, std::bit_cast<std::uint64_t>(mine),
               [&](int, std::uint64_t v) { out = std::max(out, std::bit_cast<double>(v)); });
      return out;
    };
    r.min = [this, rank](std::uint64_t mine) {
      std::uint64_t out = ~0ull;
      exchange(rank, mine, [&](int, std::uint64_t v) { out = std::min(out, v); });
      return out;
    };
    r.sum = [this, rank](std::uint64_t mine) {
      std::uint64_t out = 0;
      exchange(rank, mine, [&](int, std::uint64_t v) { out += v; });
      return out;
    };
    r.sum_below = [this, rank](std::uint64_t mine) {
      std::uint64_t out = 0;
      exchange(rank, mine, [&](int from, std::uint64_t v) { out += from < rank ? v : 0; });
      return out;
    };
    r.broadcast = [this, rank](const std::string& mine, int root) {
      texts_[static_cast<std::size_t>(rank)] = mine;
      meet_.arrive_and_wait();
      std::string out = texts_[static_cast<std::size_t>(root)];
      meet_.arrive_and_wait();
      return out;
    };
    r.all_gather = [this, rank](std::span<const double> mine, std::vector<double>& all) {
      spans_[static_cast<std::size_t>(rank)] = mine;
      meet_.arrive_and_wait();
      all.clear();
      for (const std::span<const double> part : spans_) all.insert(all.end(), part.begin(), part.end());
      meet_.arrive_and_wait();
    };
    return r;
  }

 private:
  template <typename Read>
  void exchange(int rank, std::uint64_t mine, Read&& read) {
    numbers_[static_cast<std::size_t>(rank)] = mine;
    meet_.arrive_and_wait();
    for (int k = 0; k < ranks_; ++k) read(k, numbers_[static_cast<std::size_t>(k)]);
    meet_.arrive_and_wait();
  }

  int ranks_;
  std::barrier<> meet_;
  std::vector<std::uint64_t> numbers_;
  std::vector<std::string> texts_;
  std::vector<std::span<const double>> spans_;
};

/// Each of `ranks` ranks' window build of `spec` (or the CaseError each threw).
struct RankBuild {
  std::optional<BuiltCase> built;
  std::optional<std::string> error;
};
std::vector<RankBuild> build_on_ranks(const CaseSpec& spec, int ranks) {
  ThreadRanks world(ranks);
  std::vector<RankBuild> out(static_cast<std::size_t>(ranks));
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks; ++r) {
    threads.emplace_back([&, r] {
      try {
        out[static_cast<std::size_t>(r)].built = build_case_window(spec, world.of(r));
      } catch (const CaseError& e) {
        out[static_cast<std::size_t>(r)].error = e.what();
      }
    });
  }
  for (std::thread& t : threads) t.join();
  return out;
}

/// check(b, begin, end) on each of `ranks` ranks' window build `b` of
/// `spec`, which holds the whole case's particles [begin, end).
template <class Check>
void for_each_window(const CaseSpec& spec, int ranks, Check&& check) {
  const std::vector<RankBuild> built = build_on_ranks(spec, ranks);
  for (int r = 0; r < ranks; ++r) {
    SCOPED_TRACE(testing::Message() << "rank " << r << " of " << ranks);
    const RankBuild& mine = built[static_cast<std::size_t>(r)];
    ASSERT_TRUE(mine.built) << mine.error.value_or("");
    const BuiltCase& b = *mine.built;
    ASSERT_TRUE(b.window);
    const NodeId begin = b.window->node_begin;
    check(b, begin, begin + static_cast<NodeId>(b.setup.model.node_count()));
  }
}

/// The particles of a window's load this rank owns, each at its place in
/// the whole case's load: the same particle, the same traction weight.
/// Returns how many it owns.
std::uint64_t expect_owned_load_places(const NodalLoad& load, const NodalLoad& whole_load, NodeId window_begin) {
  std::uint64_t owned = 0;
  for (std::size_t k = 0; k < load.nodes.size(); ++k) {
    if (load.whole_place[k] == NodalLoad::kNotOwned) continue;
    EXPECT_EQ(whole_load.nodes[load.whole_place[k]], load.nodes[k] + window_begin);
    EXPECT_TRUE(test::same_bits(whole_load.weight[load.whole_place[k]], load.weight[k]));
    ++owned;
  }
  return owned;
}

}  // namespace

TEST(CaseWindow, TheRanksWindowsAreTheWholeCasesCutAtTheirSlabs) {
  // A traction on the right edge, a box of initial velocity, probes on two sets.
  CaseSpec spec = load_case(
      kPlate, {"lattice.subdivisions=40", "lattice.boundary=consistent", "springs.model=central_area", "time.dt=auto"});
  spec.loads.push_back({"T", "right", {}, Vec2{0.0, 2.0e5}, TimeFunction::constant(1.0), {}, {}});
  spec.node_sets.push_back(
      {"core", NodeSetSpec::Kind::circle, LatticeEdge::left, {}, {}, {0.2, 0.05}, 0.02, {}, {}, 0.0, 0.0, 0.0, {}});
  spec.initial_velocities.push_back({"core", {0.0, -3.0}, {}});
  spec.probes.push_back({"C", {0.21, 0.049}, "core", {}, {}, {}});
  ASSERT_FALSE(window_build_refusal(spec));
  const BuiltCase whole = build_case(spec);
  for (const int ranks : {1, 2, 3, 5}) {
    std::uint64_t owned = 0;
    for_each_window(spec, ranks, [&](const BuiltCase& b, NodeId begin, NodeId end) {
      test::expect_same_model(b.setup.model, model_window(whole.setup.model, begin, end));
      if (ranks > 1) EXPECT_LT(10 * b.setup.model.node_count(), 7 * whole.setup.model.node_count());
      // dt, the counts and the probes are the whole case's.
      EXPECT_TRUE(test::same_bits(b.dt_bound, whole.dt_bound));
      EXPECT_TRUE(test::same_bits(b.setup.dt, whole.setup.dt));
      EXPECT_EQ(b.steps, whole.steps);
      EXPECT_EQ(b.counts.nodes, whole.counts.nodes);
      EXPECT_EQ(b.counts.springs, whole.counts.springs);
      ASSERT_EQ(b.probes.size(), whole.probes.size());
      for (std::size_t p = 0; p < b.probes.size(); ++p) {
        EXPECT_EQ(b.probes[p].node, whole.probes[p].node) << b.probes[p].name;
        EXPECT_TRUE(test::same_bits(b.probes[p].position, whole.probes[p].position));
      }
      // Walls, loads and initial velocities hold the window's particles of the whole's.
      const auto window_of = [&](const NodeSet& set) {
        NodeSet in;
        for (const NodeId n : set)
          if (n >= begin && n < end) in.push_back(n - begin);
        return in;
      };
      for (std::size_t w = 0; w < whole.setup.walls.size(); ++w) {
        EXPECT_EQ(b.setup.walls[w].nodes, window_of(whole.setup.walls[w].nodes));
        EXPECT_EQ(b.window->wall_particles[w], whole.setup.walls[w].nodes.size());
      }
      EXPECT_EQ(b.setup.initial_velocities[0].nodes, window_of(whole.setup.initial_velocities[0].nodes));
      const NodalLoad& load = b.setup.loads[0];
      const NodalLoad& whole_load = whole.setup.loads[0];
      ASSERT_EQ(load.nodes, window_of(whole_load.nodes));
      EXPECT_EQ(load.whole_count, whole_load.nodes.size());
      owned += expect_owned_load_places(load, whole_load, begin);
    });
    EXPECT_EQ(owned, whole.setup.loads[0].nodes.size()) << "each load particle owned by one rank";
  }
}

TEST(CaseWindow, AnIrregularLatticesWindowsAreTheWholeCasesCutAtTheirSlabsWithItsLanczosDt) {
  // Random lattices (a rectangle, a domain with a hole), elastic, brittle with a slit, softening: every rank
  // holds the whole model's window of its slab and its edges' halo (masses, stiffnesses, couplings, strengths,
  // softening energies and onsets), the Lanczos dt of the whole lattice bit for bit, and the whole's walls,
  // probes and node sets cut to it.
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {kRandomPlate, {"lattice.spacing=4e-3"}},
      {kRandomPlate, {"lattice.spacing=4e-3", "springs.kinematics=small", "lattice.seed=7"}},
      {kPlateWithHole, {"lattice.spacing=4e-3"}},
      {kGriffith, {"lattice.kind=random", "lattice.seed=3", "springs.model=triangle_springs", "lattice.spacing=4e-3"}},
      {kGriffith,
       {"lattice.kind=random", "lattice.seed=5", "springs.model=triangle_springs", "lattice.spacing=4e-3",
        "fracture.softening=exponential", "fracture.tensile_strength=3e6", "fracture.fracture_energy=100"}},
  };
  for (const auto& [path, overrides] : cases) {
    SCOPED_TRACE(path + " " + (overrides.empty() ? "" : overrides.back()));
    CaseSpec spec;
    try {
      spec = load_case(path, overrides);
    } catch (const CaseError& e) {
      FAIL() << e.what();
    }
    ASSERT_TRUE(is_triangulated(spec));
    ASSERT_FALSE(window_build_refusal(spec));
    const BuiltCase whole = build_case(spec);
    for (const int ranks : {1, 2, 3}) {
      std::set<SpringId> held_slit;  // the whole's slit springs some window holds
      for_each_window(spec, ranks, [&](const BuiltCase& b, NodeId begin, NodeId end) {
        test::expect_same_model(b.setup.model, model_window(whole.setup.model, begin, end));
        EXPECT_TRUE(test::same_bits(b.dt_bound, whole.dt_bound));
        EXPECT_EQ(b.dt_bound_from, whole.dt_bound_from);
        EXPECT_EQ(b.steps, whole.steps);
        EXPECT_EQ(b.counts.nodes, whole.counts.nodes);
        EXPECT_EQ(b.counts.springs, whole.counts.springs);
        EXPECT_EQ(b.counts.triangles, whole.counts.triangles);
        if (ranks > 1) EXPECT_LT(10 * b.setup.model.node_count(), 8 * whole.setup.model.node_count());
        for (std::size_t k = 0; k < b.lattice.node_count(); ++k)
          ASSERT_TRUE(test::same_bits(b.lattice.position[k], whole.lattice.position[k + begin]));
        ASSERT_EQ(b.probes.size(), whole.probes.size());
        for (std::size_t p = 0; p < b.probes.size(); ++p) EXPECT_EQ(b.probes[p].node, whole.probes[p].node);
        const auto window_of = [&](const NodeSet& set) {
          NodeSet in;
          for (const NodeId n : set)
            if (n >= begin && n < end) in.push_back(n - begin);
          return in;
        };
        for (const auto& [name, set] : whole.node_sets) EXPECT_EQ(b.node_sets.at(name), window_of(set)) << name;
        for (std::size_t w = 0; w < whole.setup.walls.size(); ++w) {
          EXPECT_EQ(b.setup.walls[w].nodes, window_of(whole.setup.walls[w].nodes));
          EXPECT_EQ(b.window->wall_particles[w], whole.setup.walls[w].nodes.size());
        }
        // The slit's springs start broken where the window holds them: the whole's, by its ids.
        EXPECT_EQ(b.window->initially_broken.size(), whole.setup.initially_broken.size());
        const SpringArrays& s = b.setup.model.springs;
        const SpringArrays& w = whole.setup.model.springs;
        for (const SpringId e : b.setup.initially_broken) {
          SpringId in_whole = ~0u;
          for (const SpringId k : whole.setup.initially_broken)
            if (w.node_i[k] == s.node_i[e] + begin && w.node_j[k] == s.node_j[e] + begin) in_whole = k;
          EXPECT_NE(in_whole, ~0u) << "window spring " << e;
          held_slit.insert(in_whole);
        }
        // Rank 0 of a case that breaks keeps the whole triangulation, for the records.
        EXPECT_EQ(b.window->lattice != nullptr, spec.fracture.enabled && b.window->node_begin == 0);
        if (b.window->lattice) EXPECT_EQ(b.window->lattice->spring_count(), whole.lattice.spring_count());
      });
      EXPECT_EQ(held_slit.size(), whole.setup.initially_broken.size());
    }
  }
}

TEST(CaseWindow, TheFemsWindowsHoldTheWholeMeshsElementsAndMassesAtTheirSlabs) {
  // The paper's hole at the centre, so that some rows lose particles: each
  // window's elements are the whole mesh's among its particles, in the
  // whole's order and with the same shape-function gradients to the bit;
  // its masses are the whole's, its edge rows included (the rows built
  // around it hold every element of theirs); dt is the whole's.
  // On irregular lattices (a random rectangle, a random domain with a hole)
  // each window holds its elements with a particle of its own and theirs.
  CaseSpec plate = load_case(kPlate, {"solver=fem", "lattice.subdivisions=40", "time.dt=auto"});
  DefectSpec hole;
  hole.kind = DefectSpec::Kind::hole;
  hole.centre = {0.2, 0.052};
  hole.radius = 0.025;
  plate.defects = {hole};
  for (const CaseSpec& spec : {plate, load_case(kRandomPlate, {"solver=fem", "lattice.spacing=4e-3"}),
                               load_case(kPlateWithHole, {"solver=fem", "lattice.spacing=4e-3"})}) {
    SCOPED_TRACE(spec.source.string());
    ASSERT_FALSE(window_build_refusal(spec));
    const BuiltCase whole = build_case(spec);
    const auto& whole_fem = dynamic_cast<const fem::LinearTriangleModel&>(*whole.setup.internal_forces);
    for (const int ranks : {2, 3, 5}) {
      std::uint64_t owned_elements = 0;
      for_each_window(spec, ranks, [&](const BuiltCase& b, NodeId begin, NodeId end) {
        EXPECT_LT(10 * b.setup.model.node_count(), 7 * whole.setup.model.node_count());
        EXPECT_TRUE(test::same_bits(b.dt_bound, whole.dt_bound));
        EXPECT_TRUE(test::same_bits(b.setup.dt, whole.setup.dt));
        for (NodeId n = begin; n < end; ++n) {
          ASSERT_TRUE(test::same_bits(b.setup.model.mass[n - begin], whole.setup.model.mass[n])) << "particle " << n;
          ASSERT_TRUE(
              test::same_bits(b.setup.model.reference_position[n - begin], whole.setup.model.reference_position[n]));
        }
        // The whole's elements with all three particles in the window, in order.
        const auto& fem = dynamic_cast<const fem::LinearTriangleModel&>(*b.setup.internal_forces);
        std::size_t k = 0;
        for (std::size_t e = 0; e < whole_fem.element_count(); ++e) {
          const auto& v = whole_fem.element_nodes(e);
          if (!std::all_of(v.begin(), v.end(), [&](NodeId n) { return n >= begin && n < end; })) continue;
          ASSERT_LT(k, fem.element_count());
          for (int c = 0; c < 3; ++c) EXPECT_EQ(fem.element_nodes(k)[c] + begin, v[c]);
          EXPECT_TRUE(test::same_bits(fem.element(k).area, whole_fem.element(e).area));
          for (int g = 0; g < 3; ++g)
            EXPECT_TRUE(test::same_bits(fem.element(k).shape_gradient[g], whole_fem.element(e).shape_gradient[g]));
          ++k;
        }
        EXPECT_EQ(k, fem.element_count());
        // The rank's slab: the sums of the global bands are cut at its edges.
        const auto& bands = b.setup.sum_band_node_begin;
        ASSERT_EQ(bands.size(), b.window->whole_schedule.node_begin.size());
        EXPECT_EQ(bands.front(), 0u);
        EXPECT_EQ(bands.back(), b.setup.model.node_count());
        owned_elements += k;
      });
      EXPECT_GT(owned_elements, whole_fem.element_count());  // the windows overlap by a row
    }
  }
}

TEST(CaseWindow, BadInputOneRankFindsIsRefusedOnEveryRankWithItsMessage) {
  // Two walls prescribing uy of the bottom-left corner: only the lowest rank's window holds it.
  CaseSpec spec = load_case(kPlate, {"lattice.subdivisions=40"});
  spec.walls.push_back({"floor", "bottom", std::nullopt, TimeFunction::constant(0.0), {}, {}});
  const std::vector<RankBuild> built = build_on_ranks(spec, 3);
  for (const RankBuild& r : built) {
    ASSERT_TRUE(r.error);
    EXPECT_NE(r.error->find("walls 'AB' and 'floor' both prescribe uy of the particle at (0, 0) m"), std::string::npos)
        << *r.error;
  }
  // A node set no rank's window holds a particle of.
  CaseSpec empty = load_case(kPlate, {"lattice.subdivisions=40"});
  empty.node_sets.push_back(
      {"nowhere", NodeSetSpec::Kind::circle, LatticeEdge::left, {}, {}, {0.2, 0.05}, 1e-6, {}, {}, 0.0, 0.0, 0.0, {}});
  empty.probes.push_back({"N", {0.2, 0.05}, "nowhere", {}, {}, {}});
  for (const RankBuild& r : build_on_ranks(empty, 3)) {
    ASSERT_TRUE(r.error);
    EXPECT_NE(r.error->find("node set 'nowhere' holds no lattice node"), std::string::npos) << *r.error;
  }
}

namespace {

/// A breaking plate of 40 x 13 rows without a hole, its [fracture] section `fracture` (and `springs` its model).
CaseSpec breaking_plate(const std::string& fracture, const std::string& springs = "k1") {
  // A file of this test's own: ctest runs the tests of this file as processes side by side.
  const std::string path =
      testing::TempDir() + "/breaking-plate-" + testing::UnitTest::GetInstance()->current_test_info()->name() + ".toml";
  std::ofstream(path) << "[plate]\nlength = 0.4\nheight = 0.1\nthickness = 0.01\n"
                         "[lattice]\nsubdivisions = 40\nrows = 13\n"
                         "[material]\nyoungs_modulus = 17.1e9\npoisson_ratio = 0.25\ndensity = 2500.0\n"
                         "[springs]\nmodel = \""
                      << springs << "\"\n[time]\ndt = \"auto\"\nend_time = 1e-4\n[fracture]\n"
                      << fracture
                      << "\n[[walls]]\nname = \"AB\"\nnodes = \"left\"\nux = \"fixed\"\nuy = \"fixed\"\n"
                         "[[walls]]\nname = \"CD\"\nnodes = \"right\"\nux = { velocity = -1.0, end_displacement = "
                         "-1e-3 }\nuy = \"fixed\"\n";
  return load_case(path, {});
}

/// One process refuses `spec` with a message holding `what`; 3 ranks refuse it, each with that message.
void expect_refused_on_every_rank_as_one_process(const CaseSpec& spec, const std::string& what) {
  std::string serial;
  try {
    (void)build_case(spec);
  } catch (const CaseError& e) {
    serial = e.what();
  }
  ASSERT_NE(serial.find(what), std::string::npos) << serial;
  for (const RankBuild& r : build_on_ranks(spec, 3)) {
    ASSERT_TRUE(r.error);
    EXPECT_EQ(*r.error, serial);
  }
}

/// On 2, 3 and 5 ranks, each window of `spec` is the whole case's model cut
/// at its slab, bit for bit (capacities and h_c too), its spring ranges
/// name the whole's springs with the same ends, and its counts and wall
/// sizes are the whole's; `also(window, whole ids of its springs)` checks
/// the rest.
template <class Also>
void expect_windows_are_the_whole_cut(const CaseSpec& spec, const BuiltCase& whole, Also&& also) {
  ASSERT_FALSE(window_build_refusal(spec));
  for (const int ranks : {2, 3, 5}) {
    for_each_window(spec, ranks, [&](const BuiltCase& b, NodeId begin, NodeId end) {
      test::expect_same_model(b.setup.model, model_window(whole.setup.model, begin, end));
      // The law the whole model's springs soften by, on every window.
      EXPECT_EQ(b.setup.model.triangle_damage.has_value(), whole.setup.model.triangle_damage.has_value());
      EXPECT_EQ(b.counts.nodes, whole.counts.nodes);
      EXPECT_EQ(b.counts.springs, whole.counts.springs);
      EXPECT_EQ(b.counts.triangles, whole.counts.triangles);
      for (std::size_t w = 0; w < whole.setup.walls.size(); ++w)
        EXPECT_EQ(b.window->wall_particles[w], whole.setup.walls[w].nodes.size());
      // The window's spring k is the whole's spring of the k-th id its ranges list.
      std::vector<std::uint64_t> ids;
      for (const auto& [first, last] : b.window->springs)
        for (std::uint64_t e = first; e < last; ++e) ids.push_back(e);
      ASSERT_EQ(ids.size(), b.setup.model.springs.size());
      for (std::size_t k = 0; k < ids.size(); ++k) {
        ASSERT_EQ(b.setup.model.springs.node_i[k] + begin, whole.setup.model.springs.node_i[ids[k]]);
        ASSERT_EQ(b.setup.model.springs.node_j[k] + begin, whole.setup.model.springs.node_j[ids[k]]);
      }
      also(b, ids);
    });
  }
}

}  // namespace

TEST(CaseWindow, ABreakingPlatesWindowsHoldTheWholeCasesStrengthsAndNameTheirSpringsByTheWholesIds) {
  // Strengths drawn per spring by the whole lattice's id; the calibrations
  // (G_F per spring, the softening's h_c, the softening triangle springs'
  // onsets) from the rows built around each window, whose edge rows have
  // all their triangles.
  const std::string gaussian = "distribution = \"gaussian\"\nalpha = 0.2\nstandard_deviation = 25e6\nseed = 7\n";
  const std::vector<std::pair<std::string, std::string>> variants = {
      {"strength = 250e6\n" + gaussian, "k1"},
      {"strength = 250e6\n" + gaussian, "central_area"},
      {"fracture_energy = 40.0\n", "k1"},
      {"tensile_strength = 5e6\ndistribution = \"weibull\"\nweibull_modulus = 6.0\nseed = 3\n", "k2"},
      {"softening = \"linear\"\nfracture_energy = 40.0\nstrength = 10e6\n" + gaussian, "k1"},
      {"softening = \"linear\"\nsoftening_length = 2e-5\nstrength = 250e6\n", "k1"},
      // Softening triangle springs: each spring's onset from both its triangles, and the law.
      {"softening = \"linear\"\ntensile_strength = 4e6\nfracture_energy = 100.0\n", "triangle_springs"},
      {"softening = \"exponential\"\ntensile_strength = 4e6\nfracture_energy = 100.0\ncriterion = \"energy\"\n",
       "triangle_springs"},
  };
  for (const auto& [fracture, springs] : variants) {
    SCOPED_TRACE(springs + ", " + fracture);
    const CaseSpec spec = breaking_plate(fracture, springs);
    const BuiltCase whole = build_case(spec);
    ASSERT_FALSE(whole.setup.model.springs.capacity.empty());
    expect_windows_are_the_whole_cut(spec, whole, [](const BuiltCase&, const std::vector<std::uint64_t>&) {});
  }
}

TEST(CaseWindow, ASofteningStrengthAboveWhatTheWholePlatesSpringsAllowIsRefusedOnEveryRankAsOneProcessDoes) {
  // The bound sqrt(2 K e) / A_e is the least over the whole plate's springs: each rank's own, then the least.
  expect_refused_on_every_rank_as_one_process(
      breaking_plate("softening = \"linear\"\nfracture_energy = 1.0\nstrength = 250e6\n"), "must be below");
}

TEST(CaseWindow, APlateWithHolesIsCutIntoWindowsAsOneProcessBuildsIt) {
  // The paper's hole at the centre, one cutting the bottom edge and one
  // straddling a slab boundary: each rank builds its rows less the holes'
  // particles, numbered as the whole holed lattice numbers them.
  CaseSpec spec = breaking_plate("strength = 250e6\n");
  const double L = 0.4 / 40;
  const auto hole = [](Vec2 centre, double radius) {
    DefectSpec d;
    d.kind = DefectSpec::Kind::hole;
    d.centre = centre;
    d.radius = radius;
    return d;
  };
  spec.defects = {hole({0.2, 0.052}, 2.5 * L), hole({0.1, 0.0}, 1.5 * L), hole({0.3, 0.035}, 2.0 * L)};
  const BuiltCase whole = build_case(spec);
  ASSERT_LT(whole.counts.nodes, 40u * 13u);
  expect_windows_are_the_whole_cut(spec, whole, [](const BuiltCase&, const std::vector<std::uint64_t>&) {});
  // A hole that removes nothing is refused on every rank as one process refuses it.
  spec.defects.push_back(hole({0.2, 0.2}, 0.1 * L));
  expect_refused_on_every_rank_as_one_process(spec, "removes no particle: it lies outside the plate");
}

TEST(CaseWindow, ASlitAndAWeakZoneAreCutIntoWindowsAsOneProcessBuildsThem) {
  // The slit's springs start broken on each window that holds them (its
  // halo's too, which the rank computes), and the window knows the whole
  // plate's list for the crack tracker; the weak zone's capacities are the
  // whole's.
  CaseSpec spec = breaking_plate("strength = 250e6\n");
  DefectSpec slit;
  slit.kind = DefectSpec::Kind::slit;
  slit.from = {0.1, 0.01};
  slit.to = {0.14, 0.09};
  DefectSpec weak;
  weak.kind = DefectSpec::Kind::weak_zone;
  weak.box = true;
  weak.box_min = {0.25, 0.0};
  weak.box_max = {0.3, 0.1};
  weak.factor = 0.5;
  spec.defects = {slit, weak};
  const BuiltCase whole = build_case(spec);
  ASSERT_GT(whole.setup.initially_broken.size(), 10u);
  std::vector<std::uint64_t> whole_slit(whole.setup.initially_broken.begin(), whole.setup.initially_broken.end());
  std::sort(whole_slit.begin(), whole_slit.end());
  expect_windows_are_the_whole_cut(spec, whole, [&](const BuiltCase& b, const std::vector<std::uint64_t>& ids) {
    EXPECT_EQ(b.window->initially_broken, whole_slit);
    // The window's broken springs are the whole's it holds.
    std::vector<std::uint64_t> held;
    for (std::size_t k = 0; k < ids.size(); ++k)
      if (std::binary_search(whole_slit.begin(), whole_slit.end(), ids[k])) held.push_back(k);
    EXPECT_EQ(std::vector<std::uint64_t>(b.setup.initially_broken.begin(), b.setup.initially_broken.end()), held);
  });
}

TEST(CaseWindow, NodeSetsOnTheBoundaryHoldTheWholeCasesParticlesOnEveryWindow) {
  // A window's cut rows are no boundary: its springs' triangles are counted
  // on the rows built around it, so the boundary, a segment of it and an arc
  // of the hole's rim hold the window's particles of the whole case's sets.
  CaseSpec spec = breaking_plate("strength = 250e6\n");
  DefectSpec hole;
  hole.kind = DefectSpec::Kind::hole;
  hole.centre = {0.2, 0.052};
  hole.radius = 0.025;
  spec.defects = {hole};
  NodeSetSpec top_right;
  top_right.name = "right_half_of_top";
  top_right.kind = NodeSetSpec::Kind::segment;
  top_right.from = {0.2, 0.1039};
  top_right.to = {0.4, 0.1039};
  NodeSetSpec rim;
  rim.name = "rim";
  rim.kind = NodeSetSpec::Kind::arc;
  rim.centre = hole.centre;
  rim.radius = hole.radius;
  rim.to_degrees = 360.0;
  spec.node_sets = {top_right, rim};
  spec.loads.push_back({"T", "right_half_of_top", {}, Vec2{0.0, -2.0e5}, TimeFunction::constant(1.0), {}, {}});
  spec.probes.push_back({"R", {0.2, 0.03}, "rim", {}, {}, {}});
  spec.probes.push_back({"B", {0.0, 0.05}, "boundary", {}, {}, {}});
  const BuiltCase whole = build_case(spec);
  ASSERT_GT(whole.node_sets.at("rim").size(), 10u);
  std::uint64_t owned_load = 0;
  expect_windows_are_the_whole_cut(spec, whole, [&](const BuiltCase& b, const std::vector<std::uint64_t>&) {
    // Every particle of the window, its halo rows' too.
    const NodeId begin = b.window->node_begin, end = begin + static_cast<NodeId>(b.setup.model.node_count());
    for (const char* name : {"boundary", "right_half_of_top", "rim", "left", "top"}) {
      NodeSet held, whole_cut;
      for (const NodeId n : b.node_sets.at(name)) held.push_back(n + begin);
      for (const NodeId n : whole.node_sets.at(name))
        if (n >= begin && n < end) whole_cut.push_back(n);
      EXPECT_EQ(held, whole_cut) << name;
    }
    for (std::size_t p = 0; p < whole.probes.size(); ++p) EXPECT_EQ(b.probes[p].node, whole.probes[p].node);
    owned_load += expect_owned_load_places(b.setup.loads[0], whole.setup.loads[0], begin);
  });
  // Each load particle owned by one rank, on each of the three rank counts.
  EXPECT_EQ(owned_load, 3 * whole.setup.loads[0].nodes.size());
}

TEST(CaseWindow, LatdemCheckSaysWhatEachRanksWindowHolds) {
  // `latdem check --ranks P` (rank_holdings) counts, from the whole lattice
  // one process builds, what each rank's window will hold: the same
  // particles and springs that rank's own build holds, on the plain plate
  // and on one with a hole across a slab boundary.
  for (const bool holed : {false, true}) {
    CaseSpec spec = load_case(kPlate, {"lattice.subdivisions=40"});
    if (holed) {
      DefectSpec d;
      d.kind = DefectSpec::Kind::hole;
      d.centre = {0.3, 0.035};
      d.radius = 0.02;
      spec.defects = {d};
    }
    const BuiltCase whole = build_case(spec);
    for (const int ranks : {2, 3, 5}) {
      const std::vector<RankHolding> holdings = rank_holdings(spec, whole, ranks);
      const std::vector<RankBuild> builds = build_on_ranks(spec, ranks);
      ASSERT_EQ(holdings.size(), static_cast<std::size_t>(ranks));
      std::uint64_t owned = 0;
      for (int r = 0; r < ranks; ++r) {
        const BuiltCase& b = *builds[static_cast<std::size_t>(r)].built;
        const RankHolding& h = holdings[static_cast<std::size_t>(r)];
        EXPECT_EQ(h.held.nodes, b.setup.model.node_count()) << ranks << " ranks, rank " << r << ", hole " << holed;
        EXPECT_EQ(h.held.springs, b.setup.model.springs.size()) << ranks << " ranks, rank " << r;
        EXPECT_LT(h.bytes, estimated_memory_bytes(whole.counts.nodes, spec));
        owned += h.own_particles;
      }
      EXPECT_EQ(owned, whole.counts.nodes);
    }
  }
  // More ranks than bands is refused by the option's name, as mpirun would be.
  const CaseSpec spec = load_case(kPlate, {"lattice.subdivisions=40"});
  EXPECT_THROW((void)rank_holdings(spec, build_case(spec), 1000), CaseError);
}
