#pragma once
// The run's energy bookkeeping, kept beside the state it describes: with the
// kinetic and elastic energy (computed from the state when asked), the
// balance kinetic + elastic + damping + fracture = external work closes to
// round-off (docs/validation.md), and a checkpoint carries it whole.
namespace latdem {

struct EnergyAccounts {
  double external_work = 0.0;    ///< work of the loads and walls on the plate so far, J
  double damping_work = 0.0;     ///< energy the viscous damping has taken out, J (trapezoidal in time)
  double damping_power = 0.0;    ///< the damping's power at the last step, W: the next trapezoid's left end
  double fracture_energy = 0.0;  ///< elastic energy the broken springs held when they broke, J

  /// One step of the damping's work by the trapezoidal rule, ending at `power`.
  void add_damping_step(double dt, double power) {
    damping_work += 0.5 * dt * (damping_power + power);
    damping_power = power;
  }
};

}  // namespace latdem
