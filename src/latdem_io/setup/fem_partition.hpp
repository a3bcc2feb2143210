#pragma once
// The slabs the FEM's elements are shared among MPI ranks by: the bands a
// DEM model of the same lattice would have (about 64, or lattice.bands; the
// plate's of rows). `latdem check` counts them to say how many ranks a case
// can take, and a run over ranks cuts the FEM at them.
#include "latdem/dem/band_schedule.hpp"
#include "latdem_io/setup/case_setup.hpp"

namespace latdem::io {

BandSchedule fem_partition(const CaseSpec& spec, const BuiltCase& built);

}  // namespace latdem::io
