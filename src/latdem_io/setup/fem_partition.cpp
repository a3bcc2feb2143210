#include "latdem_io/setup/fem_partition.hpp"

namespace latdem::io {

BandSchedule fem_partition(const CaseSpec& spec, const BuiltCase& built) {
  const auto& lat = built.lattice;
  const auto bands = static_cast<std::size_t>(spec.bands.value_or(0));
  if (built.hex_rows)
    return band_schedule(lat, *built.hex_rows, rows_per_band_for(built.hex_rows->geometry.rows, bands));
  return band_schedule_by_connectivity(lat.node_count(), lat.spring_i, lat.spring_j, lat.triangle_nodes,
                                       nodes_per_band_for(lat.node_count(), bands));
}

}  // namespace latdem::io
