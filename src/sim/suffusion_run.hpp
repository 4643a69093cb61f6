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
#include <string>

#include <cstdint>
#include <cstddef>

namespace dfmdem {

struct SuffusionOutcome {
  double sim_time = 0, wall_time = 0;
  std::uint64_t steps = 0;
  double eroded_mass = 0, m_e_fines = 0, m_e_total = 0;
  std::size_t eroded = 0, coarse_escaped = 0;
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

}  // namespace dfmdem
