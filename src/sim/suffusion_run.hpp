#pragma once
// A coupled suffusion run ([simulation] kind = "suffusion", SPEC §6-8): the
// specimen from its grading (or a packing file), the outlet plate, the
// Dynamic Fluid Mesh on the coarse skeleton with the gradient schedule, fines
// dragged and removed once they have passed the plate, every monitor of
// SPEC §8, ParaView snapshots and checkpoints. Writes the run directory of
// SPEC §15: summary.json, timeseries.csv, eroded.csv, layers.csv,
// regions.csv (when regions are set), vtk/, checkpoints/, plots/,
// specimen/ (the generated specimen and its report), scenario.toml (the
// scenario as read, for restarts).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/kind.hpp"
#include "core/vec3.hpp"

namespace dfmdem {

struct SuffusionOutcome {
  double sim_time = 0, wall_time = 0;
  std::uint64_t steps = 0;
  double eroded_mass = 0, m_e_fines = 0, m_e_total = 0;
  std::size_t eroded = 0, coarse_escaped = 0;
};

// A particle that left the specimen (eroded.csv's row): fines through the
// outlet plate, or anything that escaped the container.
struct ErodedRecord {
  std::int64_t id;
  double time, diameter, mass;  // [s], [m], [kg]
  Vec3 x0;                      // its position at t = 0 [m]
  Kind kind;
};

struct SuffusionRunOptions {
  std::string plot_script;   // "": no plots
  std::string restart;       // checkpoint to continue from ("": a fresh run)
  std::uint64_t stop_after_steps = 0;  // testing aid: stop (as if killed) after this many run steps, 0: never
};

// Reads the scenario (all sections; bad input throws ScenarioError before
// anything is written), runs it and writes out_dir. With opt.restart the
// scenario is the one stored in the checkpoint and the run continues in
// out_dir, whose outputs are cut back to the checkpoint's moment first.
// `source` names the scenario in messages and resolves its relative paths.
SuffusionOutcome run_suffusion_scenario(const std::string& toml_text, const std::string& source,
                                        const std::string& out_dir, const SuffusionRunOptions& opt);
// `dfmdem run --restart CHECKPOINT --out DIR`.
SuffusionOutcome restart_suffusion_run(const std::string& checkpoint, const std::string& out_dir,
                                       const SuffusionRunOptions& opt);

class DemEngine;
class CoupledModel;

// A suffusion run driven step by step (the Python module): the same run as
// run_suffusion_scenario, cut into steps. The constructor reads the scenario
// (ScenarioError on bad input, before anything is written), builds the
// specimen and the model and opens the run directory's outputs.
//
//   Simulation sim(text, "my.toml", "runs/x");
//   sim.run_until(0.01);          // simulated seconds
//   sim.set_gradient(2.0);        // from now on, instead of the schedule
//   sim.step(5000);
//   sim.finish();                 // last row, summary.json, plots
class Simulation {
 public:
  Simulation(const std::string& toml_text, const std::string& source, const std::string& out_dir,
             const SuffusionRunOptions& opt = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  void step(std::uint64_t n = 1);  // n DEM steps (past the scenario's duration too)
  void run_until(double t);        // steps until the simulated time reaches t [s]
  void run();                      // to the scenario's duration
  // Writes the last monitor row, summary.json and the plots; later calls
  // return the same outcome and step() refuses.
  SuffusionOutcome finish();
  bool finished() const;

  double time() const;               // simulated time [s]
  std::uint64_t steps() const;       // DEM steps so far
  std::uint64_t steps_total() const; // the scenario's duration in DEM steps
  const DemEngine& engine() const;
  const CoupledModel& model() const;
  void set_gradient(double i);  // hydraulic gradient [-] from the next fluid step on
  double gradient() const;
  // timeseries.csv's columns and the rows written so far (the same values).
  static const std::vector<std::string>& monitor_names();
  const std::vector<std::vector<double>>& monitor_rows() const;
  const std::vector<ErodedRecord>& eroded() const;  // in order of removal
  const std::string& out_dir() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dfmdem
