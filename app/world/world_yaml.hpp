// A WorldSpec written back as a world file (worlds/SCHEMA.md), so that a world built in code — a
// MotionBenchMaker problem (app/commands/benchmark_command.hpp, mbmProblemWorld) — can be run,
// edited and debugged with `cosmos validate` and `cosmos run`. loadWorld(file of worldYaml(w))
// gives back w's written fields exactly: numbers in their shortest form that reads back to the same
// double, orientations as unit quaternions [w, x, y, z] (their rotation matrices read back to
// within a rounding, ~1e-16).
#pragma once

#include <string>

#include "app/world/world.hpp"

namespace cosmos {

/// The YAML of `world`'s name, description; robot urdf (absolute), frame, base, q0, v0;
/// simulation duration, dt, seed; controller law, task; fields v_max, w_max,
/// self_collision.disabled_pairs; every primitive obstacle and its pose; the goals (joint- or
/// task-space, tolerances, dwell); the whole planner section when the world plans; success
/// reach_goals, no_collision, within, min_clearance. Every other key is left out, i.e. at the
/// loader's default. Throws LoadError naming world.file and the element for what these keys cannot
/// say: a trajectory, a mesh or map obstacle, an obstacle motion, field or random range, a random
/// start or goal, two obstacles of one name.
std::string worldYaml(const WorldSpec& world);

}  // namespace cosmos
