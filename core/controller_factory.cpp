#include "core/controller_factory.hpp"

#include <functional>
#include <stdexcept>

#include "core/controller_joint.hpp"
#include "core/controller_khatib.hpp"
#include "core/mistry_controllers.hpp"
#include "core/nakanishi_controllers.hpp"

namespace cosmos {

namespace {
using Maker = std::function<std::unique_ptr<Controller>(const Model&, const ControllerConfig&)>;

template <typename T>
Maker maker() {
  return [](const Model& m, const ControllerConfig& c) { return std::make_unique<T>(m, c); };
}

const std::vector<std::pair<std::string, Maker>>& registry() {
  static const std::vector<std::pair<std::string, Maker>> makers = {
      {"khatib", maker<KhatibController>()},
      {"vel_integration", maker<VelIntegration>()},
      {"vel_no_integration", maker<VelNoIntegration>()},
      {"acc_hsu", maker<AccHsu>()},
      {"acc_simplified_m", maker<AccSimplifiedM>()},
      {"acc_simplified", maker<AccSimplified>()},
      {"gauss", maker<Gauss>()},
      {"dyn_decoupling", maker<DynDecoupling>()},
      {"dyn_decoupling_m", maker<DynDecouplingM>()},
      {"computed_torque", maker<ComputedTorqueController>()},
      {"pd_gravity", maker<PdGravityController>()},
      {"fa", maker<FullyActuated>()},
      {"far", maker<FullyActuatedReduced>()},
      {"uan", maker<UnderactuatedNullSpace>()},
      {"uacf", maker<UnderactuatedConstraintForce>()},
      {"uapn", maker<UnderactuatedNullMotion>()},
  };
  return makers;
}
}  // namespace

const std::vector<std::string>& controllerNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [name, make] : registry()) n.push_back(name);
    return n;
  }();
  return names;
}

const std::vector<std::string>& mistryControllerNames() {
  static const std::vector<std::string> names = {"fa", "far", "uan", "uacf", "uapn"};
  return names;
}

const std::vector<std::string>& nakanishiControllerNames() {
  static const std::vector<std::string> names = {"vel_integration", "vel_no_integration",
                                                 "acc_hsu",         "acc_simplified_m",
                                                 "acc_simplified",  "gauss",
                                                 "dyn_decoupling",  "dyn_decoupling_m"};
  return names;
}

std::unique_ptr<Controller> makeController(const std::string& name, const Model& model,
                                           const ControllerConfig& config) {
  for (const auto& [known, make] : registry()) {
    if (known == name) return make(model, config);
  }
  std::string list;
  for (const std::string& n : controllerNames()) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown controller '" + name + "' (known: " + list + ")");
}

}  // namespace cosmos
