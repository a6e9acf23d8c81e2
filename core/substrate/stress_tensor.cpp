#include "substrate/stress_tensor.h"

#include <Eigen/Eigenvalues>

namespace depostress {

std::array<double, 3> principal_stresses(const Stress& s) {
  Eigen::SelfAdjointEigenSolver<Mat3> solver(s.matrix(), Eigen::EigenvaluesOnly);
  const Vec3 e = solver.eigenvalues();  // ascending
  return {e[2], e[1], e[0]};
}

}  // namespace depostress
