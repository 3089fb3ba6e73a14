// The benchmark trajectories of nakanishi §6.1 as closed-form task references: the "figure 8"
// (height and width 0.225 m, vertical plane, 4 s and 2 s per cycle), the "star-like" pattern of
// eight out-and-back minimum-jerk pointing movements (1 s and 0.5 s each), and the 5 cm horizontal
// step, each optionally with a fixed orientation target (nakanishi experiments 7-8). The pointing
// movements are Hogan's minimum-jerk profile (N. Hogan, "An organizing principle for a class of
// voluntary movements", J. Neurosci. 4(11), 1984):
//   p(s) = p0 + (p1 − p0)(10s³ − 15s⁴ + 6s⁵),  s = t/T,
// with ṗ and p̈ its exact time derivatives.
//
// Where the paper is silent, the choices made here (documented at each factory function):
// - figure 8: an upright "8" (two loops stacked vertically), the Lissajous curve
//   p = c + (a/2) sin(2ωt) u + (a/2) sin(ωt) v, ω = 2π/period, so that its width along u and its
//   height along v are both a; default plane the world y-z plane (u = y horizontal, v = z up); it
//   starts at the crossing point c; 3 cycles per run.
// - star: radius 0.1 m; one pointing movement is one minimum-jerk segment (out OR in), so a
//   direction takes 2 segments and the star 16; directions k·45°, k = 0…7, counter-clockwise from
//   u towards v.
// - step: the target jumps by 0.05 m along world y at t = 0 and is held for 3 s.
// Outside [0, duration()] every trajectory holds its end point at rest.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/task.hpp"

namespace cosmos {

/// Hogan's minimum-jerk movement from p0 to p1 [m] in T [s], evaluated at t [s]: s = t/T clamped to
/// [0, 1], so the reference is p0 at rest before t = 0 and p1 at rest after t = T; ṗ [m/s] and p̈
/// [m/s²] are the exact derivatives. T ≤ 0 gives a step to p1 at t = 0 (zero derivatives).
/// Orientation fields are left at identity / zero.
TaskReference minimumJerk(const Vector3& p0, const Vector3& p1, double T, double t);

/// A benchmark trajectory: a kind and its parameters, evaluated in closed form. Build one with the
/// factory functions below; copyable, allocation-free to evaluate.
class Trajectory {
 public:
  enum class Kind { PointToPoint, Figure8, Star, Step };

  /// The reference at time t [s] (world frame). Outside [0, duration()] the start / end point at
  /// rest. With an orientation target: orientation = that target, ω = ω̇ = 0; without: identity.
  TaskReference at(double t) const;

  /// Length of one run [s].
  double duration() const { return duration_; }
  Kind kind() const { return kind_; }
  /// The fixed orientation target, if one was given.
  const std::optional<Eigen::Quaterniond>& orientation() const { return orientation_; }

  friend Trajectory pointToPoint(const Vector3&, const Vector3&, double,
                                 const std::optional<Eigen::Quaterniond>&);
  friend Trajectory figure8(const Vector3&, double, int, double, const Vector3&, const Vector3&,
                            const std::optional<Eigen::Quaterniond>&);
  friend Trajectory star(const Vector3&, double, double, const Vector3&, const Vector3&,
                         const std::optional<Eigen::Quaterniond>&);
  friend Trajectory step(const Vector3&, const Vector3&, double, double,
                         const std::optional<Eigen::Quaterniond>&);

 private:
  Trajectory() = default;

  Kind kind_ = Kind::PointToPoint;
  Vector3 p0_ = Vector3::Zero();  // start, or centre of the figure 8 / star [m]
  Vector3 p1_ = Vector3::Zero();  // end of the point-to-point move; p0 + offset of the step [m]
  Vector3 u_ = Vector3::UnitY();  // in-plane horizontal axis (unit)
  Vector3 v_ = Vector3::UnitZ();  // in-plane vertical axis (unit)
  double size_ = 0.0;             // figure 8 width = height [m]; star radius [m]
  double period_ = 0.0;           // figure 8 period; star segment time; point-to-point T [s]
  double stepTime_ = 0.0;         // time of the step [s]
  double duration_ = 0.0;         // [s]
  std::optional<Eigen::Quaterniond> orientation_;
};

/// Minimum-jerk point-to-point movement from p0 to p1 [m] in T > 0 [s].
/// Throws std::invalid_argument on T ≤ 0 or non-finite input.
Trajectory pointToPoint(const Vector3& p0, const Vector3& p1, double T,
                        const std::optional<Eigen::Quaterniond>& orientation = std::nullopt);

/// The "figure 8" of nakanishi §6.1 (experiments 1-2, 7-8): centre c [m], one cycle in `period`
/// [s] (paper: 4 s slow, 2 s fast), `cycles` ≥ 1 cycles, width along `horizontal` and height along
/// `vertical` both `size` [m] (paper: 0.225 m). An upright 8,
///   p = c + (size/2) sin(2ωt) u + (size/2) sin(ωt) v,  ω = 2π/period,
/// starting (t = 0) and ending at the crossing point c with velocity (size ω) u + (size ω / 2) v,
/// not at rest. `horizontal` and `vertical` are normalised and must be orthogonal (the paper's
/// "vertical plane": y-z with the defaults). duration = cycles · period.
/// Throws std::invalid_argument on period ≤ 0, cycles < 1, size < 0 or non-orthogonal axes.
Trajectory figure8(const Vector3& center, double period, int cycles = 3, double size = 0.225,
                   const Vector3& horizontal = Vector3::UnitY(),
                   const Vector3& vertical = Vector3::UnitZ(),
                   const std::optional<Eigen::Quaterniond>& orientation = std::nullopt);

/// The "star-like" pattern of nakanishi §6.1 (experiments 3-6): from the centre c [m], for
/// k = 0…7 in turn, a minimum-jerk pointing movement out to c + radius (cos θ_k u + sin θ_k v),
/// θ_k = k·45°, then one back in to c, each taking `segmentTime` [s] (paper: 1 s slow, 0.5 s
/// fast per pointing movement). Every segment starts and ends at rest. duration = 16 ·
/// segmentTime. Radius [m]: not given in the paper; nakanishiTasks uses 0.1 m.
/// Throws std::invalid_argument on segmentTime ≤ 0, radius < 0 or non-orthogonal axes.
Trajectory star(const Vector3& center, double segmentTime, double radius = 0.1,
                const Vector3& horizontal = Vector3::UnitY(),
                const Vector3& vertical = Vector3::UnitZ(),
                const std::optional<Eigen::Quaterniond>& orientation = std::nullopt);

/// The step response of nakanishi §6.1 (experiment 9): the target is `start` [m] before
/// `stepTime` [s] and `start + offset` from then on (paper: 5 cm horizontally; default 0.05 m
/// along world y). A discontinuous target: ṗ = p̈ = 0 everywhere. duration = `duration` [s] (not
/// in the paper; default 3 s, several settling times of the paper's high gains).
/// Throws std::invalid_argument on duration ≤ 0, stepTime outside [0, duration) or non-finite
/// input.
Trajectory step(const Vector3& start, const Vector3& offset = Vector3(0.0, 0.05, 0.0),
                double duration = 3.0, double stepTime = 0.0,
                const std::optional<Eigen::Quaterniond>& orientation = std::nullopt);

/// The task-space gain settings of nakanishi §6.1: "high" is 80 % of the gains at the first sign
/// of instability; "low" is high / 2.
enum class GainSetting { High, Low };

/// Which family of controllers the gains are for (nakanishi §3): velocity-based (controllers 1-2,
/// nakanishi (74-76): only K_p [1/s] and K_o used) or acceleration- and force-based (3-8,
/// nakanishi (77-79)).
enum class GainLaw { Velocity, Acceleration };

/// The paper's task-space gains (nakanishi §6.1): velocity-based K_p = 10, K_o = 50 (high);
/// acceleration/force-based K_p = 50, K_o = 1000, K_d = √50, K_a = √1000 (high); low halves
/// K_p and K_o and takes K_d = √K_p, K_a = √K_o. (Footnote 4: controller 3 needed K_o = 400,
/// K_a = √400 — not applied here.) For the velocity law K_d and K_a are set to zero.
TaskGains nakanishiGains(GainSetting setting, GainLaw law);

/// One of the nine benchmark experiments of nakanishi §6.1.
struct BenchmarkTask {
  std::string name;       ///< e.g. "figure8_slow"
  Trajectory trajectory;  ///< the desired motion
  bool orientation;       ///< true: control position and orientation (6-D task), else position
  GainSetting gains;      ///< task-space gain setting the paper uses for this experiment
};

/// The nine experiments of nakanishi §6.1, in the paper's order, about `center` [m] (world frame),
/// in the world y-z plane, steps along +y:
///   1 figure8_slow        figure 8, 4 s/cycle, 3 cycles, high gains
///   2 figure8_fast        figure 8, 2 s/cycle, 3 cycles, high gains
///   3 star_slow_high      star, 1 s per pointing movement, radius 0.1 m, high gains
///   4 star_fast_high      star, 0.5 s per pointing movement, high gains
///   5 star_slow_low       star, 1 s, low gains
///   6 star_fast_low       star, 0.5 s, low gains
///   7 figure8_orient_slow figure 8, 4 s/cycle, orientation held at `orientation`, high gains
///   8 figure8_orient_fast figure 8, 2 s/cycle, orientation held at `orientation`, high gains
///   9 step                5 cm step along +y at t = 0, held 3 s, high gains
/// Only 7 and 8 carry the orientation target; the others leave it identity.
std::vector<BenchmarkTask> nakanishiTasks(const Vector3& center,
                                          const Eigen::Quaterniond& orientation);

}  // namespace cosmos
