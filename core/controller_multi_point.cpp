#include "core/controller_multi_point.hpp"

#include <utility>

#include "core/kinematics.hpp"

namespace cosmos {

MultiPointLaw::MultiPointLaw(const Model& model, const ControllerConfig& config,
                             std::vector<PointTask> tasks, int follow, BaseMode base, double Kw,
                             double Kqd)
    : Controller(model, config),
      tasks_(std::move(tasks)),
      follow_(follow),
      base_(base),
      Kw_(Kw),
      Kqd_(Kqd),
      law_(std::in_place, model, tasks_, base, config_.qRest, Kw, Kqd, config.singular),
      references_(tasks_.size()) {}

void MultiPointLaw::reset(const VectorX& q, const VectorX& v) {
  Controller::reset(q, v);
  law_.emplace(model_, tasks_, base_, config_.qRest, Kw_, Kqd_, config_.singular);
  forwardKinematics(model_, data_, q, v);
  for (std::size_t k = 0; k < tasks_.size(); ++k) {
    const SE3 X = framePlacement(model_, data_, tasks_[k].frame);
    references_[k] = TaskReference{};
    references_[k].p = X.p;
    references_[k].orientation = Eigen::Quaterniond(X.R);
  }
}

void MultiPointLaw::control(const VectorX& q, const VectorX& v, const TaskReference& reference,
                            VectorX& tau) {
  if (follow_ >= 0) references_[static_cast<std::size_t>(follow_)] = reference;
  law_->computeTorque(q, v, references_, tau);
}

void MultiPointLaw::addExtraTorque(const VectorX& extraTorque, VectorX& tau) {
  law_->addNullSpaceTorque(extraTorque, tau);
}

}  // namespace cosmos
