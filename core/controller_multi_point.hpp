// The multi-point controller (core/multi_point_controller.hpp, abiko (8-11)) behind the Controller
// interface, for the episode's servo step: task `follow` tracks the servo's reference (the world's
// goals), every other task holds the value its frame had at reset(). The base class measures
// ControllerConfig::frame; the field torques come in through the tasks' null space (below). The
// law's own dynamic coefficients are evaluated at every servo tick (MultiPointController).
#pragma once

#include <optional>
#include <vector>

#include "core/controller.hpp"
#include "core/multi_point_controller.hpp"

namespace cosmos {

class MultiPointLaw : public Controller {
 public:
  /// follow: index of the task that tracks the reference, −1 for none. Kw, Kqd: posture stiffness
  /// [1/s²] and damping [1/s] of MultiPointController, around ControllerConfig::qRest (or the
  /// posture at reset). Throws std::invalid_argument as MultiPointController does.
  MultiPointLaw(const Model& model, const ControllerConfig& config, std::vector<PointTask> tasks,
                int follow, BaseMode base, double Kw, double Kqd);

  std::string name() const override { return "multi_point"; }
  /// Also takes the held tasks' references: their frames' values at q, at rest.
  void reset(const VectorX& q, const VectorX& v) override;
  /// Per task: the reference of the last servo tick (held tasks: their value at reset()).
  const std::vector<TaskReference>& references() const { return references_; }
  /// The fields' torques as the lowest priority: through the tasks' null space
  /// (MultiPointController::addNullSpaceTorque), so that they disturb no task.
  void addExtraTorque(const VectorX& extraTorque, VectorX& tau) override;

 protected:
  void control(const VectorX& q, const VectorX& v, const TaskReference& reference,
               VectorX& tau) override;

 private:
  std::vector<PointTask> tasks_;
  int follow_;
  BaseMode base_;
  double Kw_, Kqd_;
  std::optional<MultiPointController> law_;  ///< built at reset(), around the rest posture
  std::vector<TaskReference> references_;
};

}  // namespace cosmos
