#pragma once
// The ids every part of latdem names particles and connection elements by,
// whatever built the lattice: a particle's index in the model's arrays, a
// spring's index in SpringArrays. 32 bits: 4 billion of either per process.
#include <cstdint>

namespace latdem {

using NodeId = std::uint32_t;
using SpringId = std::uint32_t;

}  // namespace latdem
