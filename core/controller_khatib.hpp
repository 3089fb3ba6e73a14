// The operational-space controller of Khatib 1987 (khatib §3-§5), the COSMOS law:
//   Γ = Jᵀ F + Nᵀ Γ₀,   F = Λ (Ω F*_m − Ω̄ k_vf ẋ) + Ω̄ F_d + μ + p        (khatib (16-19), Fig. 2)
// with F*_m either trajectory tracking, F*_m = ẍ_d − k_p (x − x_d) − k_v (ẋ − ẋ_d) (khatib (19),
// the angular rows with the quaternion error of nakanishi (72)), or the velocity-limited goal
// attractor
//   ẋ_d = (k_p / k_v)(x_d − x),  ν = min(1, V_max / |ẋ_d|),  F*_m = −k_v (ẋ − ν ẋ_d)
//   (khatib (20-21))
// on the position rows, so that far from the goal the hand travels a straight line at V_max, and
// the same limit on the angular rows when W_max is finite: ω_d = −(k_o / k_a) e_o (nakanishi (72)),
// ν_o = min(1, W_max / |ω_d|), F*_o = −k_a (ω − ν_o ω_d). Ω is the selection matrix of
// motion-controlled rows, Ω̄ = I − Ω the force-controlled ones (khatib (17)). The active force is
// closed around the sensed force F_s (the force the hand applies, e.g. from core/contact.hpp's
// ForceTorqueSensor) as in Fig. 2 of khatib (17-19):
//   F_a = Ω̄ (F_d + K_f (F_d − F_s)) − Λ Ω̄ k_vf ẋ,
// so that at rest against a surface F_s = F_d (the sensed force equals the command F_d + K_f (F_d
// − F_s) transmitted to it), and a model error in p or μ leaves 1 / (1 + K_f) of its force error.
// K_f = 0 (the default) is the open-loop F_d. The motion command is Λ Ω (F*_m − Λ⁻¹ (F_a − F_s)):
// the force rows' command and the sensed contact force (friction included) reach the motion rows
// through the off-diagonal terms of Λ⁻¹, which this removes, so that Ω ẍ = Ω F*_m
// (controller_khatib.cpp). The
// selection may be set in a rotated task frame S (rows: the task axes in the world), Ω = Sᵀ Σ S on
// the position rows, Σ = diag(selection), e.g. S from a contact normal. The redundant arm is
// stabilised in the null space, Γ₀ = −ξ_q M q̇ − α ∇g (khatib (34-38) with the posture cost of
// nakanishi (9)). Singular directions are dropped from Λ (khatib §5, core/operational_space).
#pragma once

#include <limits>

#include "core/controller.hpp"

namespace cosmos {

struct KhatibOptions {
  bool attractor = false;  ///< goal attractor (khatib (20-21)) instead of trajectory tracking (19)
  double vMax = 0.3;       ///< attractor speed limit V_max [m/s]
  /// Attractor angular speed limit W_max [rad/s] (Pose and Orientation tasks); ∞ = the
  /// orientation rows track the goal orientation with the gains alone.
  double wMax = std::numeric_limits<double>::infinity();
  TaskVector selection;        ///< Ω diagonal, 1 = motion, 0 = force row; empty = all motion
  TaskVector forceTarget;      ///< F_d on the force rows [N, N·m]; empty = zero
  double forceDamping = 20.0;  ///< k_vf on the force rows [1/s]
  double forceGain = 0.0;      ///< K_f on the sensed force error F_d − F_s
  Matrix3 taskFrame = Matrix3::Identity();  ///< S of Ω = Sᵀ Σ S on the position rows
  double xi = 10.0;                         ///< ξ_q, null-space velocity damping [1/s]
  /// Add g(q) to Γ₀: since Jᵀ J̄ᵀ + Nᵀ = I, Jᵀ p + Nᵀ g = g, so gravity is compensated in the
  /// null space too. Off, as in khatib (34-38), only its task part p = J̄ᵀ g is, and the
  /// self-motion sags under gravity against the posture stiffness alone: on when the posture is a
  /// configuration to reach (a planner's intermediate goal), not a mere preference.
  bool nullSpaceGravity = false;
};

class KhatibController : public Controller {
 public:
  KhatibController(const Model& model, const ControllerConfig& config,
                   const KhatibOptions& options = {});
  std::string name() const override { return "khatib"; }
  const KhatibOptions& options() const { return options_; }
  /// ν of khatib (21) at the last servo tick (1 when not limiting; tracking mode: 1).
  double velocityScale() const { return nu_; }
  /// The force rows for the next servo ticks: Ω diagonal (1 motion, 0 force) in task frame S
  /// (orthonormal, rows the task axes in the world; position rows), K_f and k_vf [1/s]. Allocates
  /// nothing.
  void setForceTask(const TaskVector& selection, const Matrix3& taskFrame, double gain,
                    double damping);
  /// Goal attractor (khatib (20-21)) or trajectory tracking (khatib (19)) from the next servo tick.
  void setAttractor(bool attractor) { options_.attractor = attractor; }
  /// The attractor's V_max [m/s] and W_max [rad/s] (khatib (20-21)) from the next servo tick.
  void setSpeedLimits(double vMax, double wMax) {
    options_.vMax = vMax;
    options_.wMax = wMax;
  }
  /// F_d and the sensed F_s of the task rows, world frame [N, N·m], the force the hand applies to
  /// the environment. Allocates nothing.
  void setForce(const TaskVector& target, const TaskVector& sensed);

 protected:
  void control(const VectorX& q, const VectorX& v, const TaskReference& reference,
               VectorX& tau) override;

 private:
  /// Ω and Ω̄ = I − Ω from options_.selection and taskFrame.
  void updateSelection();

  KhatibOptions options_;
  TaskMatrix omega_, omegaBar_;  ///< Ω, Ω̄ (m × m)
  TaskVector sensed_;            ///< F_s (zero until setForce)
  TaskVector active_;            ///< F_a and scratch
  TaskVector xdot_;              ///< ẋ of the task rows
  double nu_ = 1.0;
};

}  // namespace cosmos
