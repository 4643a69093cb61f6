#include "sim/simulation.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <utility>

#include "coupling/coupled.hpp"
#include "scenario/keys.hpp"
#include "scenario/scenario_reader.hpp"
#include "sim/dem_run.hpp"
#include "sim/run_outputs.hpp"
#include "sim/suffusion_run.hpp"

namespace dfmdem {

namespace {

// [simulation] kind, read from a throw-away reader (the run reads everything).
std::string scenario_kind(const std::string& text, const std::string& source) {
  ScenarioReader r = ScenarioReader::from_string(text, source);
  return r.root().sub("simulation").choice(keys::simulation_kind);
}

}  // namespace

std::unique_ptr<Run> make_run(const std::string& toml_text, const std::string& source, const std::string& out_dir,
                              const RunOptions& opt) {
  const std::string kind = scenario_kind(toml_text, source);
  if (kind == "suffusion") return make_suffusion_run(toml_text, source, out_dir, opt);
  if (kind == "seepage")
    throw ScenarioError(fmt::format("{}: a \"seepage\" run (fluid only) is not stepped here; run it with `dfmdem run`",
                                    source));
  return make_dem_run(toml_text, source, out_dir, opt);
}

std::unique_ptr<Run> make_restart(const std::string& checkpoint, const std::string& out_dir, const RunOptions& opt) {
  Restart r = open_restart(checkpoint);
  const std::string kind = scenario_kind(r.scenario.text, r.scenario.source);
  if (kind == "suffusion") return make_suffusion_restart(std::move(r), out_dir, opt);
  if (kind == "dem") return make_dem_restart(std::move(r), out_dir, opt);
  throw ScenarioError(fmt::format("{}: a checkpoint of a \"{}\" run, which has none", checkpoint, kind));
}

// ---------------------------------------------------------------- Simulation

Simulation::Simulation(const std::string& toml_text, const std::string& source, const std::string& out_dir,
                       const RunOptions& opt)
    : kind_(scenario_kind(toml_text, source)), out_dir_(out_dir), run_(make_run(toml_text, source, out_dir, opt)) {
  run_->begin();
}

Simulation::~Simulation() = default;

void Simulation::check_running(const char* what) const {
  if (finished_) throw std::logic_error(fmt::format("Simulation::{}: the run is finished", what));
}

void Simulation::step(std::uint64_t n) {
  check_running("step");
  for (std::uint64_t k = 0; k < n; ++k)
    if (!run_->advance()) break;
}

void Simulation::run_until(double t) {
  check_running("run_until");
  while (run_->time() < t)
    if (!run_->advance()) break;
}

void Simulation::run() {
  check_running("run");
  while (run_->steps() < run_->steps_total())
    if (!run_->advance()) break;
}

RunOutcome Simulation::finish() {
  if (!finished_) {
    outcome_ = run_->finish();
    finished_ = true;
  }
  return outcome_;
}

const CoupledModel& Simulation::model() const {
  if (!run_->model()) throw std::logic_error(fmt::format("a \"{}\" run has no fluid model", kind_));
  return *run_->model();
}

}  // namespace dfmdem
