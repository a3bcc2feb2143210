#include "latdem/dem/simulation.hpp"

#include <fmt/format.h>
#include <stdexcept>

#include "latdem/dem/spring_forces.hpp"
#include "latdem/dem/velocity_verlet.hpp"

namespace latdem {

Simulation::Simulation(SimulationSetup setup)
    : model_(std::move(setup.model)),
      walls_(std::move(setup.walls)),
      loads_(std::move(setup.loads)),
      dt_(setup.dt),
      damping_(setup.damping) {
  const std::size_t n = model_.node_count();
  u_.assign(n, {});
  v_.assign(n, {});
  f_.assign(n, {});
  free_.assign(n, {1.0, 1.0});
  std::vector<int> owner_x(n, -1), owner_y(n, -1);
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    for (NodeId node : walls_[w].nodes) {
      for (auto [prescribed, owner, flag] : {std::tuple{walls_[w].ux.has_value(), &owner_x, &free_[node].x},
                                             std::tuple{walls_[w].uy.has_value(), &owner_y, &free_[node].y}}) {
        if (!prescribed) continue;
        if ((*owner)[node] >= 0 && (*owner)[node] != static_cast<int>(w)) {
          throw std::invalid_argument(fmt::format("walls \"{}\" and \"{}\" both prescribe a displacement of node {}",
                                                  walls_[(*owner)[node]].name, walls_[w].name, node));
        }
        (*owner)[node] = static_cast<int>(w);
        *flag = 0.0;
      }
    }
  }
  reactions_.assign(walls_.size(), {});
  refresh();
}

void Simulation::refresh() {
  for (const RigidWall& wall : walls_) impose_wall_motion(wall, time_, u_, v_);
  evaluate_forces(false);
  input_power_ = input_power();
  damping_power_ = damping_power();
}

void Simulation::evaluate_forces(bool want_energy) {
  if (want_energy) {
    elastic_energy_ = compute_spring_forces_and_energy(model_.springs, model_.kinematics, u_, f_);
  } else {
    compute_spring_forces(model_.springs, model_.kinematics, u_, f_);
  }
  elastic_energy_current_ = want_energy;
  // Reactions and wall power use spring forces alone: a load on a prescribed
  // component goes straight into the wall.
  wall_power_ = 0.0;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    reactions_[w] = latdem::wall_reaction(walls_[w], f_);
    wall_power_ += wall_power(walls_[w], f_, time_);
  }
  for (const NodalLoad& load : loads_) add_nodal_load(load, time_, f_);
}

void Simulation::step(bool want_energy) {
  kick_first_half(v_, f_, model_.inverse_mass, dt_, damping_);
  drift(u_, v_, dt_);
  ++steps_;
  time_ = static_cast<double>(steps_) * dt_;  // no drift of t from repeated additions
  for (const RigidWall& wall : walls_) impose_wall_motion(wall, time_, u_, v_);
  evaluate_forces(want_energy);
  kick_second_half(v_, f_, model_.inverse_mass, dt_, damping_);
  for (const RigidWall& wall : walls_) impose_wall_motion(wall, time_, u_, v_);

  const double p_in = input_power();
  const double p_damp = damping_power();
  external_work_ += 0.5 * dt_ * (input_power_ + p_in);
  damping_work_ += 0.5 * dt_ * (damping_power_ + p_damp);
  input_power_ = p_in;
  damping_power_ = p_damp;
}

double Simulation::input_power() const {
  double p = wall_power_;
  for (const NodalLoad& load : loads_) {
    const Vec2 force = load.force_at(time_);
    for (NodeId node : load.nodes) p += force.x * free_[node].x * v_[node].x + force.y * free_[node].y * v_[node].y;
  }
  return p;
}

double Simulation::damping_power() const {
  if (damping_ == 0.0) return 0.0;
  return 2.0 * damping_ * kinetic_energy();
}

double Simulation::kinetic_energy() const {
  double ke = 0.0;
  for (std::size_t n = 0; n < v_.size(); ++n) {
    ke += model_.mass[n] * (free_[n].x * v_[n].x * v_[n].x + free_[n].y * v_[n].y * v_[n].y);
  }
  return 0.5 * ke;
}

double Simulation::elastic_energy() {
  if (!elastic_energy_current_) {
    elastic_energy_ = latdem::elastic_energy(model_.springs, model_.kinematics, u_);
    elastic_energy_current_ = true;
  }
  return elastic_energy_;
}

}  // namespace latdem
