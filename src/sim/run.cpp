#include "sim/run.hpp"

#include <stdexcept>

namespace dfmdem {

RunOutcome Run::run() {
  begin();
  while (steps() < steps_total())
    if (!advance()) {
      RunOutcome cut;
      cut.sim_time = time();
      cut.steps = steps();
      return cut;
    }
  return finish();
}

const std::vector<ErodedRecord>& Run::eroded() const {
  static const std::vector<ErodedRecord> kNone;
  return kNone;
}

double Run::gradient() const { throw std::logic_error("this run has no fluid, hence no hydraulic gradient"); }

void Run::set_gradient(double) { throw std::logic_error("this run has no fluid, hence no hydraulic gradient"); }

}  // namespace dfmdem
