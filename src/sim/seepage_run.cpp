#include "sim/seepage_run.hpp"

#include <fmt/format.h>

#include <ostream>

#include "core/atomic_file.hpp"
#include "dfmdem/version.hpp"
#include "fluid/seepage.hpp"
#include "scenario/seepage_scenario.hpp"
#include "sim/run_outputs.hpp"

namespace dfmdem {

namespace {

void write_profiles(const std::string& path, const fluid::SeepageResult& r, bool analytic) {
  write_atomically(path, [&](std::ostream& os) {
    os << "time_s,z_m,pressure_Pa\n";
    for (const auto& b : r.blocks) {
      for (std::size_t i = 0; i < b.z.size(); ++i) {
        os << fmt::format("{:.9g},{:.9g},{:.12g}\n", b.time, b.z[i], analytic ? b.analytic[i] : b.pressure[i]);
      }
    }
  });
}

const char* scheme_name(fluid::Scheme s) {
  return s == fluid::Scheme::Implicit ? "implicit" : s == fluid::Scheme::Explicit ? "explicit" : "steady";
}

}  // namespace

SeepageOutcome run_seepage_scenario(const std::string& scenario_path, const std::string& out_dir,
                                    const std::string& plot_script) {
  const SeepageScenario sc = read_seepage_scenario(scenario_path);
  {
    const fluid::SeepageSpec& sp = sc.spec;
    const fluid::SeepageResult r = fluid::run_seepage(sp);
    make_directories(out_dir + "/plots");
    write_profiles(out_dir + "/profile.csv", r, false);
    write_profiles(out_dir + "/profile_analytic.csv", r, true);
    std::string errors;
    for (const auto& b : r.blocks) {
      errors += fmt::format("{}{{\"time_s\": {:.9g}, \"max_error_rel\": {:.6g}}}", errors.empty() ? "" : ", ", b.time, b.max_error);
      fmt::print("t = {:.3g} s: max |p - p_analytic| = {:.3f} % of the load\n", b.time, 100 * b.max_error);
    }
    write_atomically(out_dir + "/summary.json", [&](std::ostream& os) {
      os << "{\n";
      os << fmt::format("  \"kind\": \"seepage\",\n  \"name\": \"{}\",\n  \"model\": \"{}\",\n", sc.name, sc.model);
      os << fmt::format("  \"mesh\": \"{}\",\n  \"scheme\": \"{}\",\n  \"mesh_cells\": {},\n", sp.mesh_3d ? "3d" : "1d",
                        scheme_name(sp.scheme), r.cells);
      os << fmt::format("  \"dt\": {:.9g},\n  \"length\": {:.9g},\n  \"dx\": {:.9g},\n  \"permeability\": {:.9g},\n",
                        sp.dt, sp.column.length, sp.column.dx, sp.column.permeability);
      os << fmt::format("  \"viscosity\": {:.9g},\n  \"compressibility\": {:.9g},\n  \"diffusivity\": {:.9g},\n",
                        sp.column.viscosity, sp.compressibility, r.diffusivity);
      os << fmt::format("  \"p_top\": {:.9g},\n  \"p_bottom\": {:.9g},\n  \"p_initial\": {:.9g},\n", sp.p_top,
                        sp.p_bottom, sp.p_initial);
      os << fmt::format("  \"profile_errors\": [{}],\n", errors);
      os << fmt::format("  \"mass_balance_worst\": {:.3g},\n  \"explicit_substeps\": {},\n", r.worst_balance, r.substeps);
      os << fmt::format("  \"porosity\": {:.9g},\n  \"porosity_initial\": {:.9g},\n", sp.column.porosity, sp.column.porosity);
      os << "  \"fines_content\": 0,\n  \"count_coarse\": 0,\n  \"count_fine\": 0,\n  \"m_e_fines\": 0,\n";
      os << "  \"m_e_total\": 0,\n  \"eroded_mass\": 0,\n";
      os << fmt::format("  \"steps\": {},\n  \"sim_time\": {:.9g},\n  \"wall_time\": {:.6g},\n", r.steps,
                        r.blocks.empty() ? 0.0 : r.blocks.back().time, r.wall_s);
      os << fmt::format("  \"threads\": 1,\n  \"seed\": 0,\n  \"dfmdem_version\": \"{}\"\n}}\n", dfmdem::kVersion);
    });
    SeepageOutcome out{r.cells, static_cast<std::uint64_t>(r.steps), r.wall_s, false};
    if (!plot_script.empty()) out.plotted = make_plots(plot_script, out_dir);
    if (out.plotted || plot_script.empty())
      fmt::print("wrote {}/profile.csv, summary.json, plots/profile.png ({} cells, {} steps, {:.3f} s)\n", out_dir,
                 r.cells, r.steps, r.wall_s);
    return out;
  }
}

}  // namespace dfmdem
