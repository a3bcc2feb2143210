#include "latdem/dem/nodal_load.hpp"

namespace latdem {

void add_nodal_load(const NodalLoad& load, double t, std::span<Vec2> f) {
  const Vec2 force = load.force_at(t);
  for (std::size_t k = 0; k < load.nodes.size(); ++k) f[load.nodes[k]] += load.on(k, force);
}

}  // namespace latdem
