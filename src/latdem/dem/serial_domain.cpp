#include "latdem/dem/serial_domain.hpp"

#include <stdexcept>

namespace latdem {

Vec2 SerialDomain::watched_displacement(std::size_t) const {
  throw std::logic_error("one process reads its watched particles' u from the Simulation itself");
}

std::span<const std::uint32_t> SerialDomain::elements() const {
  throw std::logic_error("one process computes the FEM's elements whole, not as a part");
}

}  // namespace latdem
