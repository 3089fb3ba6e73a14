// A URDF with a model's body inertias written back into the file the model was loaded from.
#pragma once

#include <string>

#include "core/model.hpp"

namespace cosmos {

/// The text of `model.sourceFile` with, for each moving body i, the <inertial> of the link that
/// made it (Model::bodyName[i]) replaced by model.inertia[i] (mass, centre of mass as the origin,
/// I_c in link axes, 17 significant digits) and the <inertial> of the fixed links merged into that
/// body removed (their inertia is in the body's already), so that loadUrdf of the text gives back
/// the same body inertias. Everything else — kinematics, limits, geometry, comments — is kept.
/// `viscous` (size nv or empty) becomes <dynamics damping="…"/> of each joint. Throws LoadError for
/// a body with m ≤ 0, which a URDF <inertial> cannot hold.
std::string urdfWithInertias(const Model& model, const VectorX& viscous = {});

}  // namespace cosmos
