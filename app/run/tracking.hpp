// One closed-loop tracking run: a plant, a controller on its own (possibly perturbed) model, and a
// task-space trajectory, stepped at the plant's dt with the servo and coefficient rates of khatib
// §3, §7. Measures what nakanishi §6 reports: RMS position error [m] and RMS of ‖e_o‖,
// nakanishi (72), of the true hand (with noisy or delayed sensors not the measured one).
#pragma once

#include "core/controller.hpp"
#include "core/simulator.hpp"
#include "core/trajectory.hpp"

namespace cosmos {

struct TrackingResult {
  double rmsPosition = 0.0;     ///< √(mean ‖p_d − p‖²) [m]
  double rmsOrientation = 0.0;  ///< √(mean ‖e_o‖²), zero for position-only tasks
  double maxPosition = 0.0;     ///< max ‖p_d − p‖ [m]
  long saturations = 0;         ///< joint-ticks at the effort limit
  long singularTicks = 0;       ///< servo ticks with a singular task direction
  bool diverged = false;        ///< the plant or the controller produced a non-finite value
  double peakTorque = 0.0;      ///< max |τ_i| applied [N·m]
};

/// Runs `trajectory` from the plant's current state for trajectory.duration(). The controller is
/// reset at the start. Allocates nothing per step.
TrackingResult trackTrajectory(Plant& plant, Controller& controller, const Trajectory& trajectory,
                               const RateOptions& rates);

}  // namespace cosmos
