#pragma once

#include <Eigen/Core>

namespace hhpso {

using Vector3 = Eigen::Vector3d;
/// A list of 3-D points, one per row. Row-major so numpy sees an (n, 3) array without a copy.
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

}  // namespace hhpso
