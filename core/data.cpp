#include "core/data.hpp"

namespace cosmos {

Data::Data(const Model& model)
    : liMi(model.nbodies),
      oMi(model.nbodies),
      oMf(model.frames.size()),
      v(model.nbodies, Motion::Zero()),
      a(model.nbodies, Motion::Zero()),
      aGravity(model.nbodies, Motion::Zero()),
      f(model.nbodies, Force::Zero()),
      Ycrb(model.nbodies),
      Ia(model.nbodies, Matrix6::Zero()),
      pa(model.nbodies, Force::Zero()),
      U(Matrix6X::Zero(6, model.nv)),
      Dinv(MatrixX::Zero(model.nv, model.nv)),
      u(VectorX::Zero(model.nv)),
      Fminv(model.nbodies, Matrix6X::Zero(6, model.nv)),
      Aminv(model.nbodies, Matrix6X::Zero(6, model.nv)),
      tau(VectorX::Zero(model.nv)),
      nle(VectorX::Zero(model.nv)),
      g(VectorX::Zero(model.nv)),
      ddq(VectorX::Zero(model.nv)),
      M(MatrixX::Zero(model.nv, model.nv)),
      Minv(MatrixX::Zero(model.nv, model.nv)),
      J(Matrix6X::Zero(6, model.nv)) {}

bool check(const Model& model, const Data& data) {
  const auto bodies = static_cast<std::size_t>(model.nbodies);
  const bool perBody = data.liMi.size() == bodies && data.oMi.size() == bodies &&
                       data.v.size() == bodies && data.a.size() == bodies &&
                       data.aGravity.size() == bodies && data.f.size() == bodies &&
                       data.Ycrb.size() == bodies && data.Ia.size() == bodies &&
                       data.pa.size() == bodies && data.Fminv.size() == bodies &&
                       data.Aminv.size() == bodies && data.oMf.size() == model.frames.size();
  if (!perBody) return false;
  for (int i = 0; i < model.nbodies; ++i) {
    if (data.Fminv[i].cols() != model.nv || data.Aminv[i].cols() != model.nv) return false;
  }
  const int n = model.nv;
  return data.U.cols() == n && data.Dinv.rows() == n && data.Dinv.cols() == n &&
         data.u.size() == n && data.tau.size() == n && data.nle.size() == n && data.g.size() == n &&
         data.ddq.size() == n && data.M.rows() == n && data.M.cols() == n &&
         data.Minv.rows() == n && data.Minv.cols() == n && data.J.cols() == n;
}

}  // namespace cosmos
