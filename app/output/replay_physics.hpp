// The replay scene's contact, constraint and floating-base content from a run document
// (replay_physics.cpp), called by replaySceneOfRun (replay_scene.cpp).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "app/output/replay.hpp"
#include "core/model.hpp"

namespace cosmos {

/// A run file's number, NaN for null (no value).
double runNumber(const nlohmann::json& x);

/// For the ticks of `scene` (its first scene.times.size() samples, bodies posed): the contact
/// points and forces (samples.contacts), the constraints and their forces at the frames' origins
/// (constraints, samples.constraint_force), and the plots: sensed vs desired force (samples.wrench
/// of the first sensor, samples.force_target), constraint forces λ, kinetic energy (constrained or
/// floating-base runs) and the total momentum (floating base). `element` is kept at the key being
/// read; json::exception and std::invalid_argument propagate.
void addRunPhysics(ReplayScene& scene, const nlohmann::json& run, const Model& model,
                   std::string& element);

}  // namespace cosmos
