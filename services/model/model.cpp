#include "model.hpp"

#include <algorithm>
#include <atomic>
#include <limits>
#include <stdexcept>

#include "data_checks.hpp"

namespace tauguard::model {

std::uint64_t newModelId() {
  static std::atomic<std::uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}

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
    if (a > b)
      a = parent[a];
    else
      b = parent[b];
  }
  return a;
}

double Model::totalMass() const {
  double m = baseMass;
  for (const auto& I : inertia) m += I.mass;
  return m;
}

Data::Data(const Model& model)
    : model_id(model.id),
      q(VectorX::Constant(model.nv, std::numeric_limits<double>::quiet_NaN())),
      oMi(model.nv),
      S(Matrix6X::Zero(6, model.nv)),
      M(MatrixX::Zero(model.nv, model.nv)),
      g(VectorX::Zero(model.nv)),
      c(VectorX::Zero(model.nv)),
      tau(VectorX::Zero(model.nv)),
      m_c(model.nv, 0.0),
      h_c(model.nv, Vector3::Zero()),
      I_c(model.nv, Matrix3::Zero()),
      m_body(model.nv, 0.0),
      h_world(model.nv, Vector3::Zero()),
      I_world(model.nv, Matrix3::Zero()),
      v(model.nv, Vector6::Zero()),
      a(model.nv, Vector6::Zero()),
      f(model.nv, Vector6::Zero()),
      L(MatrixX::Zero(model.nv, model.nv)),
      subtree_end(static_cast<std::size_t>(model.nv)),
      path(static_cast<std::size_t>(model.nv)) {
  for (int k = model.nv - 1; k >= 0; --k) {
    int& end = subtree_end[static_cast<std::size_t>(k)];
    end = std::max(end, k + 1);
    const int p = model.parent[static_cast<std::size_t>(k)];
    if (p >= 0) subtree_end[static_cast<std::size_t>(p)] = std::max(subtree_end[p], end);
  }
}

}  // namespace tauguard::model

namespace tauguard::model::detail {

void throwOtherModel(const char* function, const Model& model, const Data& data) {
  throw std::invalid_argument(
      std::string(function) + ": the Data was made for another Model (Model id " +
      std::to_string(data.model_id) + ", nv " + std::to_string(data.q.size()) +
      ") than the one given ('" + model.name + "', id " + std::to_string(model.id) + ", nv " +
      std::to_string(model.nv) + "): make one Data per Model with Data(model)");
}

void throwNoKinematics(const char* function, const Model& model) {
  throw std::invalid_argument(
      std::string(function) + ": the Data of '" + model.name +
      "' holds no kinematics: call forwardKinematics(model, data, q) first, or the "
      "overload that takes q");
}

void throwSize(const char* function, const char* argument, long rows, long cols, long expected_rows,
               long expected_cols) {
  auto shape = [](long r, long c) {
    return c == 1 ? std::to_string(r) : std::to_string(r) + " x " + std::to_string(c);
  };
  throw std::invalid_argument(std::string(function) + ": " + argument + " has size " +
                              shape(rows, cols) + ", the model needs " +
                              shape(expected_rows, expected_cols));
}

void throwIndex(const char* function, const char* what, long index, long lowest, long end) {
  throw std::invalid_argument(std::string(function) + ": " + what + " " + std::to_string(index) +
                              " is out of range [" + std::to_string(lowest) + ", " +
                              std::to_string(end) + ")");
}

}  // namespace tauguard::model::detail
