#include "fluid/boundary.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dfmdem::fluid {

double GradientSchedule::at(double t) const {
  switch (kind) {
    case Kind::Constant: return gradient;
    case Kind::Steps: {
      double i = gradient;
      for (std::size_t k = 0; k < step_times.size() && k < step_values.size(); ++k) {
        if (t >= step_times[k]) i = step_values[k];
      }
      return i;
    }
    case Kind::Ramp: {
      if (ramp_duration <= 0 || t >= ramp_duration) return ramp_to;
      const double w = std::max(t, 0.0) / ramp_duration;
      return (1 - w) * gradient + w * ramp_to;
    }
    case Kind::Cyclic:
      return period > 0 ? gradient * std::sin(2 * std::numbers::pi * t / period) : gradient;
  }
  return gradient;
}

BoundaryPressure gradient_pressures(double i, double length, FlowDirection dir, double density, double gravity) {
  const double dp = std::abs(i) * density * gravity * length;
  const bool top_inlet = (dir == FlowDirection::Downward) == (i >= 0);
  return top_inlet ? BoundaryPressure::top_bottom(dp, 0.0) : BoundaryPressure::top_bottom(0.0, dp);
}

}  // namespace dfmdem::fluid
