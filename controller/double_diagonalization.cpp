#include "controller/double_diagonalization.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace tauguard::controller {

template <int N>
bool doubleDiagonalization(const SquareMatrix<N>& M, const SquareMatrix<N>& K,
                           const ColumnVector<N>& zeta, SquareMatrix<N>& D) {
  // Step (iii): M = L L^T. Eigen's LLT lets NaN through (NaN <= 0 is false): checked here.
  if (!M.allFinite() || !K.allFinite()) {
    D.setZero();
    return false;
  }
  Eigen::LLT<SquareMatrix<N>> llt(M);
  if (llt.info() != Eigen::Success) {
    D.setZero();
    return false;
  }
  const auto L = llt.matrixL();
  // A = L^-1 K L^-T  (two triangular solves, then symmetrised against round-off).
  SquareMatrix<N> X = L.solve(K);                          // L^-1 K
  SquareMatrix<N> A = L.solve(X.transpose()).transpose();  // L^-1 K L^-T
  A = 0.5 * (A + A.transpose()).eval();
  Eigen::SelfAdjointEigenSolver<SquareMatrix<N>> es;
  if constexpr (N == 2 || N == 3)
    es.computeDirect(A);
  else
    es.compute(A);
  if (es.info() != Eigen::Success) {
    D.setZero();
    return false;
  }
  // Step (i): Q = L U, K0 = diag(lambda).
  SquareMatrix<N> Q = llt.matrixL() * es.eigenvectors();
  ColumnVector<N> d0;
  for (int i = 0; i < N; ++i) d0[i] = 2.0 * zeta[i] * std::sqrt(std::max(es.eigenvalues()[i], 0.0));
  // Step (ii): D = Q diag(2 zeta sqrt(lambda)) Q^T.
  D.noalias() = Q * d0.asDiagonal() * Q.transpose();
  return true;
}

template bool doubleDiagonalization<1>(const SquareMatrix<1>&, const SquareMatrix<1>&,
                                       const ColumnVector<1>&, SquareMatrix<1>&);
template bool doubleDiagonalization<2>(const SquareMatrix<2>&, const SquareMatrix<2>&,
                                       const ColumnVector<2>&, SquareMatrix<2>&);
template bool doubleDiagonalization<6>(const SquareMatrix<6>&, const SquareMatrix<6>&,
                                       const ColumnVector<6>&, SquareMatrix<6>&);

}  // namespace tauguard::controller
