// How a run over MPI ranks cuts the lattice (latdem_mpi/mpi_domain.hpp):
// slabs of whole bands, about equal in particles, and the halo of each
// boundary: exactly the particles its crossing springs and triangles touch,
// which on the hexagonal lattice is one row on each side.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "latdem_io/setup/case_setup.hpp"
#include "latdem_mpi/mpi_domain.hpp"

namespace {

using latdem::NodeId;

latdem::io::BuiltCase plate(const std::vector<std::string>& overrides = {}) {
  return latdem::io::build_case(latdem::io::load_case(LATDEM_SOURCE_DIR "/cases/plate-elastic.toml", overrides));
}

TEST(Slabs, AreWholeBandsOfAboutEqualParticlesOnAnyRankCount) {
  const auto built = plate();
  const latdem::BandSchedule& s = built.setup.model.schedule;
  const std::size_t bands = s.bands();
  ASSERT_GE(bands, 4u);
  std::size_t widest_band = 0;
  for (std::size_t b = 0; b < bands; ++b)
    widest_band = std::max<std::size_t>(widest_band, s.node_begin[b + 1] - s.node_begin[b]);
  for (int ranks = 1; ranks <= static_cast<int>(bands); ++ranks) {
    const auto first = latdem::mpi::slab_bands(s, ranks);
    ASSERT_EQ(first.size(), static_cast<std::size_t>(ranks) + 1);
    EXPECT_EQ(first.front(), 0u);
    EXPECT_EQ(first.back(), bands);
    const double share = static_cast<double>(s.node_begin.back()) / ranks;
    for (int r = 0; r < ranks; ++r) {
      EXPECT_LT(first[r], first[r + 1]) << "every rank has a band, " << ranks << " ranks";
      const double particles = s.node_begin[first[r + 1]] - s.node_begin[first[r]];
      // Within about a band of an equal share (more where ranks are nearly as many as bands).
      if (2 * ranks <= static_cast<int>(bands))
        EXPECT_LE(std::abs(particles - share), 2.0 * static_cast<double>(widest_band)) << ranks;
    }
  }
}

TEST(Slabs, MoreRanksThanBandsAreRefusedNamingBoth) {
  const auto built = plate({"lattice.rows=5"});
  const latdem::BandSchedule& s = built.setup.model.schedule;
  try {
    (void)latdem::mpi::slab_bands(s, static_cast<int>(s.bands()) + 1);
    FAIL() << "more ranks than bands were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(s.bands() + 1) + " ranks for a lattice of " +
                                         std::to_string(s.bands()) + " slabs"),
              std::string::npos)
        << e.what();
  }
}

TEST(BoundaryHalo, IsTheRowOnEachSideOfTheBoundaryOnTheHexLattice) {
  for (const std::string model : {"k1", "central_area", "triangle_springs"}) {
    const auto built = plate({"springs.model=" + model, "material.poisson_ratio=0.25"});
    const latdem::LatticeModel& m = built.setup.model;
    const latdem::BandSchedule& s = m.schedule;
    const NodeId row = static_cast<NodeId>(built.hex_rows->geometry.subdivisions);  // rows hold n or n + 1
    for (std::size_t b = 0; b + 1 < s.bands(); ++b) {
      const auto h = latdem::mpi::boundary_halo(m, b);
      const NodeId cut = s.node_begin[b + 1];
      EXPECT_EQ(h.below_end, cut);
      EXPECT_EQ(h.above_begin, cut);
      EXPECT_GE(cut - h.below_begin, row) << model << ", boundary " << b;
      EXPECT_LE(cut - h.below_begin, row + 1) << model << ", boundary " << b;
      EXPECT_GE(h.above_end - cut, row) << model << ", boundary " << b;
      EXPECT_LE(h.above_end - cut, row + 1) << model << ", boundary " << b;
      // Every spring of the crossing has both ends in the halo.
      for (std::size_t e = s.spring_last_row[b]; e < s.spring_begin[b + 1]; ++e) {
        EXPECT_GE(m.springs.node_i[e], h.below_begin);
        EXPECT_LT(m.springs.node_j[e], h.above_end);
      }
    }
  }
}

}  // namespace
