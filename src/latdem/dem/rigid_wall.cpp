#include "latdem/dem/rigid_wall.hpp"

namespace latdem {

void impose_wall_motion(const RigidWall& wall, double t, std::span<Vec2> u, std::span<Vec2> v) {
  if (wall.ux) {
    const double ux = wall.ux->value(t);
    const double vx = wall.ux->rate_at(t);
    for (NodeId n : wall.nodes) {
      u[n].x = ux;
      v[n].x = vx;
    }
  }
  if (wall.uy) {
    const double uy = wall.uy->value(t);
    const double vy = wall.uy->rate_at(t);
    for (NodeId n : wall.nodes) {
      u[n].y = uy;
      v[n].y = vy;
    }
  }
}

Vec2 wall_reaction(const RigidWall& wall, std::span<const Vec2> spring_force) {
  Vec2 r;
  for (NodeId n : wall.nodes) r += spring_force[n];
  return r;
}

}  // namespace latdem
