// The request of every FCL distance query (collision.cpp, certification.cpp).
#pragma once

#include <fcl/narrowphase/distance_request.h>

namespace hhpso::detail {

/// libccd's GJK stops when an iteration gains less than distance_tolerance: FCL's default of
/// 1e-6 leaves distances to a cylinder up to 1e-3 m long (measured on random segments);
/// 1e-9 brings them within 1e-6 m of the exact ones for a few per cent more time.
inline fcl::DistanceRequestd fcl_distance_request() {
  fcl::DistanceRequestd request;
  request.distance_tolerance = 1e-9;
  return request;
}

}  // namespace hhpso::detail
