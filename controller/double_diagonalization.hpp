#pragma once
/// \file
/// Damping design by double diagonalization [Albu-Schaeffer, Ott, Frese, Hirzinger, ICRA 2003],
/// paper Eq. (22):  D = D(M, K, zeta).
///
/// For the linearised system  M x'' + D x' + K x = 0  with M symmetric positive definite and
/// K symmetric positive semidefinite (steps (i)-(iii) below are this file's, not the paper's
/// equation numbers), find Q with
///   (i)   M = Q Q^T,   K = Q K0 Q^T,   K0 = diag(lambda_1 <= ... <= lambda_N)  (generalised
///         eigenvalues of (K, M), i.e. squared modal eigenfrequencies), and set
///   (ii)  D = Q diag(2 zeta_i sqrt(lambda_i)) Q^T,
/// so each mode m_i = 1, k_i = lambda_i gets damping ratio zeta_i. Computed as
///   (iii) M = L L^T (Cholesky),  A = L^-1 K L^-T = U K0 U^T (symmetric eigen),  Q = L U.
/// Modes with lambda_i = 0 (PSD K, e.g. the rigid mode of a contact pair, Eq. (21)) get no
/// damping.  zeta_i are assigned to the modes in ascending order of lambda_i.
///
/// Closed form used as a check for the contact pair (11), (21): with M = diag(m_i, m_j) and
/// K = k [1 -1; -1 1],  D = 2 zeta sqrt(k mu) [1 -1; -1 1],  mu = m_i m_j / (m_i + m_j).
///
/// Fixed sizes only (no allocation): instantiated for N = 1, 2, 6.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace tauguard::controller {

template <int N>
using SquareMatrix = Eigen::Matrix<double, N, N>;
template <int N>
using ColumnVector = Eigen::Matrix<double, N, 1>;

/// \brief Damping matrix D (ii) for mass \p M (SPD) and stiffness \p K (PSD), damping ratios
/// \p zeta per mode (ascending stiffness). \return false (and D = 0) if M is not positive
/// definite, M or K is not finite, or the eigen decomposition fails.
template <int N>
bool doubleDiagonalization(const SquareMatrix<N>& M, const SquareMatrix<N>& K,
                           const ColumnVector<N>& zeta, SquareMatrix<N>& D);

/// Same with one damping ratio for every mode.
template <int N>
bool doubleDiagonalization(const SquareMatrix<N>& M, const SquareMatrix<N>& K, double zeta,
                           SquareMatrix<N>& D) {
  return doubleDiagonalization<N>(M, K, ColumnVector<N>::Constant(zeta), D);
}

/// 1-DOF special case: d = 2 zeta sqrt(k m).
inline double scalarDamping(double m, double k, double zeta) {
  return 2.0 * zeta * std::sqrt(std::max(k, 0.0) * m);
}

extern template bool doubleDiagonalization<1>(const SquareMatrix<1>&, const SquareMatrix<1>&,
                                              const ColumnVector<1>&, SquareMatrix<1>&);
extern template bool doubleDiagonalization<2>(const SquareMatrix<2>&, const SquareMatrix<2>&,
                                              const ColumnVector<2>&, SquareMatrix<2>&);
extern template bool doubleDiagonalization<6>(const SquareMatrix<6>&, const SquareMatrix<6>&,
                                              const ColumnVector<6>&, SquareMatrix<6>&);

}  // namespace tauguard::controller
