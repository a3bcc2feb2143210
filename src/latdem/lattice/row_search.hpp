#pragma once
// The row holding an id, where the ids are numbered row by row: shared by
// the hex lattice's closed form and the holed plate's.
#include <cstdint>

namespace latdem {

/// The last row of [0, rows) whose `begin(row)` (ascending in the row) is at
/// most `id`: the row holding `id`, also where rows holding nothing (emptied
/// by a hole) share a begin with the row after them.
template <class Begin>
int last_row_at_or_below(int rows, std::uint64_t id, Begin begin) {
  int lo = 0, hi = rows - 1;
  while (lo < hi) {
    const int mid = lo + (hi - lo + 1) / 2;
    if (begin(mid) <= id) {
      lo = mid;
    } else {
      hi = mid - 1;
    }
  }
  return lo;
}

}  // namespace latdem
