// The constraint keys of a world file (worlds/SCHEMA.md "Constraints and passive joints"): the
// top-level `constraints` list (holonomic constraints of the plant, core/constraint.hpp) and
// `robot.passive` (joints without actuator, the B of mistry (2, 15)). Parsed and checked here,
// called from app/world/world.cpp; app/run/episode.cpp builds the plant's and the controller's
// constraints from them.
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "app/world/world_node.hpp"
#include "core/constraint.hpp"
#include "core/model.hpp"
#include "core/operational_space.hpp"

namespace cosmos {

/// One entry of `constraints`: world-aligned directions of a frame held fixed.
struct ConstraintSpec {
  std::string frame;             ///< URDF link or frame name
  std::array<bool, 6> axes{};    ///< held rows x, y, z, rx, ry, rz (PointConstraint::axes)
  std::optional<Vector3> where;  ///< the held origin, world [m]; unset: the start placement
  double from = 0.0;             ///< held from this time on [s]
  /// Released at this time [s] (PointConstraint::until); infinity when not given.
  double until = std::numeric_limits<double>::infinity();
  SourceLocation at, frameAt, whereAt;
  /// Whether the constraint acts at t = 0 (from = 0).
  bool activeAtStart() const { return from <= 0.0; }
};

/// The passive joints of `robot.passive`.
struct PassiveSpec {
  std::vector<std::string> joints;  ///< URDF joint names
  std::vector<SourceLocation> at;   ///< where each name was written
  SourceLocation where;
};

/// The law a world with constraints or passive joints runs: a mistry law itself; khatib and gauss
/// as fa, whose mistry (13) is their constrained form (P = I gives them back); "" for the others.
std::string constrainedLawFor(const std::string& law);

/// Reads the top-level `constraints` list.
std::vector<ConstraintSpec> parseConstraints(const WorldNode& node, Problems& problems);

/// Reads `robot.passive`.
PassiveSpec parsePassive(const WorldNode& node, Problems& problems);

/// The plant's constraints at the start configuration q0: the origin held at `where` (or its
/// placement at q0), the rotations at the orientation at q0, over [from, until); one made later
/// (from > 0) without a `where` holds the placement at its activation instead (contact made
/// where the frame is then: PointConstraint::anchorOnActivation). Frames must exist.
std::vector<PointConstraint> makeConstraints(const Model& model,
                                             const std::vector<ConstraintSpec>& specs,
                                             const VectorX& q0);

/// Velocity indices of the passive joints; unknown names are skipped (checkConstraints reports
/// them).
std::vector<int> passiveIndices(const Model& model, const std::vector<std::string>& joints);

/// The rows of a `task` on `frame` that the constrained laws control while `constraints` act:
/// every row but those a constraint on the same frame holds (holdsTaskRow).
std::array<bool, 6> freeTaskAxes(TaskType task, int frame,
                                 const std::vector<PointConstraint>& constraints);

/// Frames and joints exist; the start q0 satisfies each constraint active at t = 0 given a
/// `where` (within 1 µm), and no such `where` meets a random start (q0Range, half-widths, not
/// zero); the free task rows of `frame` can be accelerated by the actuated joints on the motions
/// the constraints active at t = 0 allow at q0: J M_c⁻¹ P B has full row rank, mistry (15-17).
/// q0 of size nq.
void checkConstraints(const Model& model, int frame, TaskType task, const VectorX& q0,
                      const VectorX& q0Range, const std::vector<ConstraintSpec>& specs,
                      const PassiveSpec& passive, const SourceLocation& robotAt,
                      Problems& problems);

}  // namespace cosmos
