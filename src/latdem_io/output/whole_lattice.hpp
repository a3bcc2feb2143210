#pragma once
// What a rank that holds only its window of the lattice (an MPI rank's,
// build_case_window) knows of the whole lattice's geometry, for the records
// that name the whole's springs and particles: breaks.csv, particles.csv,
// the crack record and the fracture summary.
#include "latdem/lattice/hex_plate.hpp"
#include "latdem/lattice/triangulation.hpp"

namespace latdem::io {

struct WholeLattice {
  /// Whether the simulation holds a window alone; false: it holds the whole
  /// lattice, and places its own springs.
  bool window = false;
  /// The hex plate (with its holes), placed row by row from its closed form.
  const HexPlate* plate = nullptr;
  /// Or the whole triangulation of any other lattice: rank 0's of a case
  /// that breaks (CaseWindow::lattice); no other rank holds it.
  const Triangulation* lattice = nullptr;

  /// Whether this rank can place the whole's springs and particles.
  [[nodiscard]] bool placed() const { return !window || plate != nullptr || lattice != nullptr; }
};

}  // namespace latdem::io
