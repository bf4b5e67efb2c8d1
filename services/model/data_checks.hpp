#pragma once
/// \file
/// The argument checks every model algorithm makes, in every build type (model.hpp, Data):
/// the Data was made for this Model, forwardKinematics has filled it, vectors have the
/// Model's sizes, indices are in range. The passing path is a few integer compares and
/// allocates nothing; a failure throws std::invalid_argument naming the function and reason.

#include <string>

#include "model.hpp"

namespace tauguard::model::detail {

[[noreturn]] void throwOtherModel(const char* function, const Model& model, const Data& data);
[[noreturn]] void throwNoKinematics(const char* function, const Model& model);
[[noreturn]] void throwSize(const char* function, const char* argument, long rows, long cols,
                            long expected_rows, long expected_cols);
[[noreturn]] void throwIndex(const char* function, const char* what, long index, long lowest,
                             long end);

/// Data was sized for this Model.
inline void checkModel(const char* function, const Model& model, const Data& data) {
  if (data.model_id != model.id) [[unlikely]]
    throwOtherModel(function, model, data);
}

/// Data was sized for this Model and forwardKinematics has filled oMi and S.
inline void checkKinematics(const char* function, const Model& model, const Data& data) {
  checkModel(function, model, data);
  if (!data.kinematics_valid) [[unlikely]]
    throwNoKinematics(function, model);
}

/// A vector argument has n entries.
template <class V>
inline void checkSize(const char* function, const char* argument, const V& v, long n) {
  if (v.size() != n) [[unlikely]]
    throwSize(function, argument, v.rows(), v.cols(), n, 1);
}

/// A matrix argument is rows x cols.
template <class M>
inline void checkShape(const char* function, const char* argument, const M& m, long rows,
                       long cols) {
  if (m.rows() != rows || m.cols() != cols) [[unlikely]]
    throwSize(function, argument, m.rows(), m.cols(), rows, cols);
}

/// lowest <= index < end.
inline void checkIndex(const char* function, const char* what, long index, long lowest, long end) {
  if (index < lowest || index >= end) [[unlikely]]
    throwIndex(function, what, index, lowest, end);
}

}  // namespace tauguard::model::detail
