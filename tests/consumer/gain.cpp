#include "gain.hpp"

#include <spool/spool.hpp>

double reference_gain_of_first_order() {
  const Eigen::MatrixXd one = Eigen::MatrixXd::Ones(1, 1);
  auto l0 = spool::reference_gain(-one, one, one, one);
  return l0 ? (*l0)(0, 0) : 0.0;
}
