// TEMPORARY: core/src/calibration.cpp calls Mat2::determinant()/inverse()
// without including <Eigen/LU>; these instantiations supply the symbols until
// the core includes it. Delete this file then.
#include <Eigen/Core>
#include <Eigen/LU>
template double Eigen::MatrixBase<Eigen::Matrix2d>::determinant() const;
template const Eigen::Inverse<Eigen::Matrix2d> Eigen::MatrixBase<Eigen::Matrix2d>::inverse() const;
