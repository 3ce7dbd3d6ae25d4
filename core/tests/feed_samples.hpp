#pragma once
// Feed-limit samples for the planner's tests (test_feed_scan.cpp, test_lookahead.cpp).
#include <cmath>
#include <cstddef>
#include <vector>

#include "nurbs/feed_scan.hpp"

namespace fixtures {

using Samples = std::vector<nurbs::FeedSample<double>>;

/// A limit of `limit` mm/s over `length` mm, sampled every `ds` mm (ends included).
inline Samples constant_limit(double length, double ds, double limit) {
  Samples out;
  const auto n = static_cast<std::size_t>(std::llround(length / ds));
  for (std::size_t i = 0; i <= n; ++i) out.push_back({length * static_cast<double>(i) / static_cast<double>(n), limit});
  return out;
}

}  // namespace fixtures
