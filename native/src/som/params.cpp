#include "mocaplabel/som/params.hpp"

#include <cmath>
#include <string>

#include "mocaplabel/core/errors.hpp"

namespace mocaplabel {
namespace {

void require(bool ok, const char* name, double value, const char* rule) {
  if (!ok) throw InvalidArgument(std::string("SOM parameter ") + name + " = " + std::to_string(value) + ": " + rule);
}

}  // namespace

void SomParams::validate() const {
  // !(x > 0) rather than x <= 0, so NaN fails too.
  require(std::isfinite(epsilon) && epsilon > 0 && epsilon <= 1, "epsilon", epsilon, "must be in (0, 1]");
  require(std::isfinite(sigma) && sigma > 0, "sigma", sigma, "must be a positive number of metres");
  require(std::isfinite(lpm) && lpm >= 0 && lpm <= 1, "lpm", lpm, "must be in [0, 1]");
  require(max_iterations >= 1, "max_iterations", max_iterations, "must be at least 1");
  require(std::isfinite(tolerance) && tolerance >= 0, "tolerance", tolerance,
          "must be a non-negative number of metres");
}

}  // namespace mocaplabel
