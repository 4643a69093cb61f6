#include "sim/run.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "sim/stop_signal.hpp"

namespace dfmdem {

RunOutcome Run::run() {
  begin();
  while (steps() < steps_total()) {
    if (const int sig = stop_signal(); sig != 0 && at_checkpoint_point()) {
      checkpoint_now();
      stop_reason_ = fmt::format("stopped by {} at step {} (t = {:.6g} s); continue with dfmdem run --restart on "
                                 "the newest checkpoint in checkpoints/",
                                 signal_name(sig), steps(), time());
      fmt::print("{}\n", stop_reason_);
      RunOutcome o = finish();
      o.stop_signal = sig;
      return o;
    }
    if (!advance()) {
      RunOutcome cut;
      cut.sim_time = time();
      cut.steps = steps();
      return cut;
    }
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
