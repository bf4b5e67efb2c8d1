#include "model.hpp"

namespace tauguard::model {

int Model::linkIndex(const std::string& link_name) const {
  for (std::size_t k = 0; k < links.size(); ++k)
    if (links[k].name == link_name) return static_cast<int>(k);
  return -1;
}

int Model::jointIndex(const std::string& joint_name) const {
  for (std::size_t k = 0; k < joints.size(); ++k)
    if (joints[k].name == joint_name) return static_cast<int>(k);
  return -1;
}

std::vector<std::string> Model::jointNames() const {
  std::vector<std::string> names;
  names.reserve(joints.size());
  for (const auto& j : joints) names.push_back(j.name);
  return names;
}

bool Model::isAncestor(int a, int b) const {
  if (a < 0) return true;
  while (b > a) b = parent[b];
  return b == a;
}

int Model::branchOff(int a, int b) const {
  // Walk the deeper chain up until both meet; parent[k] < k makes "larger index" a safe
  // proxy for "not above", so no depth table is needed.
  while (a != b) {
    if (a > b) a = parent[a];
    else b = parent[b];
  }
  return a;
}

double Model::totalMass() const {
  double m = baseMass;
  for (const auto& I : inertia) m += I.mass;
  return m;
}

Data::Data(const Model& model)
    : oMi(model.nv),
      S(Matrix6X::Zero(6, model.nv)),
      M(MatrixX::Zero(model.nv, model.nv)),
      g(VectorX::Zero(model.nv)),
      c(VectorX::Zero(model.nv)),
      tau(VectorX::Zero(model.nv)),
      m_c(model.nv, 0.0),
      h_c(model.nv, Vector3::Zero()),
      I_c(model.nv, Matrix3::Zero()),
      m_w(model.nv, 0.0),
      h_w(model.nv, Vector3::Zero()),
      I_w(model.nv, Matrix3::Zero()),
      v(model.nv, Vector6::Zero()),
      a(model.nv, Vector6::Zero()),
      f(model.nv, Vector6::Zero()) {}

}  // namespace tauguard::model
