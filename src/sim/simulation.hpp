#pragma once
// A run of any kind driven step by step (the Python module): the same run
// as `dfmdem run`, cut into steps. The constructor reads the scenario
// (ScenarioError on bad input, before anything is written), builds the
// engines (a suffusion run: the specimen and the coupled model) and opens
// the run directory's outputs.
//
//   Simulation sim(text, "my.toml", "runs/x");
//   sim.run_until(0.01);          // simulated seconds
//   sim.set_gradient(2.0);        // suffusion: from now on, instead of the schedule
//   sim.step(5000);
//   sim.finish();                 // last row, summary.json, plots
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/run.hpp"

namespace dfmdem {

// The run of the scenario's [simulation] kind: "dem" (sim/dem_run.hpp) or
// "suffusion" (sim/suffusion_run.hpp); ScenarioError for "seepage" (a
// fluid-only run with no steps to drive: sim/seepage_run.hpp) and on bad input.
std::unique_ptr<Run> make_run(const std::string& toml_text, const std::string& source, const std::string& out_dir,
                              const RunOptions& opt = {});
// The continuation of a checkpoint (`dfmdem run --restart CKPT --out DIR`):
// the run of the kind of the scenario stored in it, its engines and state
// loaded; begin() cuts out_dir's outputs back to the checkpoint's moment.
// Throws (naming the file) on a file that is no checkpoint of this format.
std::unique_ptr<Run> make_restart(const std::string& checkpoint, const std::string& out_dir,
                                  const RunOptions& opt = {});

class Simulation {
 public:
  Simulation(const std::string& toml_text, const std::string& source, const std::string& out_dir,
             const RunOptions& opt = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  void step(std::uint64_t n = 1);  // n DEM steps (past the scenario's duration too)
  void run_until(double t);        // steps until the simulated time reaches t [s]
  void run();                      // to the scenario's duration
  // Writes the last monitor row, summary.json and the plots; later calls
  // return the same outcome and step() refuses.
  RunOutcome finish();
  bool finished() const { return finished_; }

  const std::string& kind() const { return kind_; }  // "dem" or "suffusion"
  double time() const { return run_->time(); }
  std::uint64_t steps() const { return run_->steps(); }
  std::uint64_t steps_total() const { return run_->steps_total(); }
  const DemEngine& engine() const { return run_->engine(); }
  // The coupled model; std::logic_error for a run without fluid.
  const CoupledModel& model() const;
  void set_gradient(double i) { run_->set_gradient(i); }  // std::logic_error without fluid
  double gradient() const { return run_->gradient(); }
  // timeseries.csv's columns and the rows written so far (the same values).
  const std::vector<std::string>& monitor_names() const { return run_->monitor_names(); }
  const std::vector<std::vector<double>>& monitor_rows() const { return run_->monitor_rows(); }
  const std::vector<ErodedRecord>& eroded() const { return run_->eroded(); }  // in order of removal
  const std::string& out_dir() const { return out_dir_; }

 private:
  void check_running(const char* what) const;
  std::string kind_, out_dir_;
  std::unique_ptr<Run> run_;
  bool finished_ = false;
  RunOutcome outcome_;
};

}  // namespace dfmdem
