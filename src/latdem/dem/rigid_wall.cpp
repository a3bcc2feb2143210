#include "latdem/dem/rigid_wall.hpp"

namespace latdem {

WallMotion wall_motion_at(const RigidWall& wall, double t) {
  return {{wall.ux ? wall.ux->value(t) : 0.0, wall.uy ? wall.uy->value(t) : 0.0},
          {wall.ux ? wall.ux->rate_at(t) : 0.0, wall.uy ? wall.uy->rate_at(t) : 0.0}};
}

void impose_wall_motion(const RigidWall& wall, double t, std::span<Vec2> u, std::span<Vec2> v) {
  impose_wall_motion(wall, wall_motion_at(wall, t), wall.nodes, u, v);
}

void impose_wall_motion(const RigidWall& wall, const WallMotion& motion, std::span<const NodeId> nodes,
                        std::span<Vec2> u, std::span<Vec2> v) {
  if (wall.ux) {
    for (NodeId n : nodes) {
      u[n].x = motion.value.x;
      v[n].x = motion.rate.x;
    }
  }
  if (wall.uy) {
    for (NodeId n : nodes) {
      u[n].y = motion.value.y;
      v[n].y = motion.rate.y;
    }
  }
}

Vec2 wall_reaction(std::span<const NodeId> nodes, std::span<const Vec2> spring_force) {
  Vec2 r;
  for (NodeId n : nodes) r += spring_force[n];
  return r;
}

}  // namespace latdem
