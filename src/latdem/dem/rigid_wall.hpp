#pragma once
// A rigid wall bonded to a set of particles: each prescribed displacement
// component of its particles follows a function of time, the other component
// (if free) is left to the springs.
#include <optional>
#include <span>
#include <string>

#include "latdem/dem/time_function.hpp"
#include "latdem/lattice/node_set.hpp"

namespace latdem {

struct RigidWall {
  std::string name;
  NodeSet nodes;
  std::optional<TimeFunction> ux;  ///< prescribed x displacement, m (nullopt: free)
  std::optional<TimeFunction> uy;  ///< prescribed y displacement, m (nullopt: free)
};

/// Where a wall's prescribed components are, and how fast they move, at one time.
struct WallMotion {
  Vec2 value;  ///< m (0 for a free component)
  Vec2 rate;   ///< m/s
};
WallMotion wall_motion_at(const RigidWall& wall, double t);

/// Sets the prescribed components of the wall's particles to their values at time t.
void impose_wall_motion(const RigidWall& wall, double t, std::span<Vec2> u, std::span<Vec2> v);
/// The same for some of its particles (the fused step does a band at a time).
void impose_wall_motion(const RigidWall& wall, const WallMotion& motion, std::span<const NodeId> nodes,
                        std::span<Vec2> u, std::span<Vec2> v);

/// The wall reaction from the wall's particles `nodes` (all, or a band's):
/// the sum of the spring forces on them, N (the force the plate exerts on the
/// wall; the wall pushes back with its negative).
Vec2 wall_reaction(std::span<const NodeId> nodes, std::span<const Vec2> spring_force);

}  // namespace latdem
