// The embedded default suffusion case (a reduced S2 box on an outlet plate),
// shortened with --set, end to end through the CLI: fines leave through the
// plate and the erosion bookkeeping is consistent (issue 5), V9 (still water),
// and a run interrupted and restarted from a checkpoint ends in the state of
// the uninterrupted run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cli_util.hpp"

namespace {

using namespace dfmdem::testing;

const std::string kCli = DFMDEM_CLI;
// 6 ms of the default: 2 ms of settling, 4 ms of flow at i = 5.
const std::string kShort = " run --set 'run.duration=\"6 ms\"' --set run.plots=false";

// Every column but the wall clock of b equals a's, row for row (NaN equals NaN).
::testing::AssertionResult same_rows(const Columns& a, const Columns& b) {
  for (const auto& [name, col] : a) {
    if (name == "wall_s") continue;
    const auto other = b.find(name);
    if (other == b.end()) return ::testing::AssertionFailure() << "no column " << name;
    if (other->second.size() != col.size()) return ::testing::AssertionFailure() << name << ": row counts differ";
    for (std::size_t k = 0; k < col.size(); ++k)
      if (!(std::isnan(col[k]) && std::isnan(other->second[k])) && col[k] != other->second[k])
        return ::testing::AssertionFailure() << name << " row " << k << ": " << col[k] << " vs " << other->second[k];
  }
  return ::testing::AssertionSuccess();
}

TEST(SuffusionRun, DefaultCaseErodesFinesAndTheBooksAgree) {
  const fs::path out = fresh_dir("suffusion_default");
  const Result r = run(kCli + kShort + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"summary.json", "timeseries.csv", "eroded.csv", "layers.csv", "scenario.toml", "view.py",
                        "specimen/specimen.txt", "specimen/summary.json", "vtk/particles.pvd", "vtk/fluid.pvd",
                        "vtk/contacts.pvd", "vtk/walls.pvd"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_TRUE(fs::is_directory(out / "checkpoints"));

  const std::string summary = slurp(out / "summary.json");
  for (const char* k : {"porosity", "porosity_initial", "fines_content", "count_coarse", "count_fine", "m_e_fines",
                        "m_e_total", "eroded_mass", "steps", "sim_time", "wall_time", "threads", "seed",
                        "dfmdem_version"})
    EXPECT_NE(summary.find(std::string("\"") + k + "\":"), std::string::npos) << k;
  const double m0_all = json_number(summary, "mass_initial_total");
  const double m0_fines = json_number(summary, "mass_initial_fines");
  const double n_fine = json_number(summary, "count_fine");
  ASSERT_GT(m0_fines, 0);

  Columns ts = read_csv(out / "timeseries.csv");
  for (const char* c :
       {"time_s", "step", "gradient", "dp_Pa", "outlet_flux_m3_s", "darcy_velocity_m_s", "permeability_m2",
        "eroded_mass_kg", "m_e_fines", "m_e_total", "fines_left", "porosity_mean_cell", "porosity_volume",
        "mean_fine_displacement_m", "contacts", "contacts_strong", "strong_cc", "strong_cf", "strong_ff", "weak_cc",
        "weak_cf", "weak_ff", "fines_in_strong_share", "coordination", "anisotropy", "strain_energy_n_J",
        "strain_energy_t_J", "kinetic_energy_J", "unbalanced_force_ratio", "volumetric_strain", "height_m",
        "fluid_velocity_mean_m_s", "re_max", "mesh_cells", "mesh_rebuilds", "wall_s"})
    EXPECT_EQ(ts[c].size(), ts["time_s"].size()) << "column " << c;
  // One momentum balance in a running scenario (issue 12): over the flow
  // phase the fluid force on all grains along the flow (coarse + fines,
  // buoyancy excluded) averages dp A within 15 %. Measured: 1.000 over the
  // full 20 ms default (0.82 before the exchange was shared at the grains'
  // own velocities).
  double ratio_sum = 0;
  int flow_rows = 0;
  for (std::size_t k = 0; k < ts["time_s"].size(); ++k)
    if (ts["seepage_force_N"][k] > 0) {
      ratio_sum += (ts["fluid_force_coarse_N"][k] + ts["fluid_force_fines_N"][k]) / ts["seepage_force_N"][k];
      ++flow_rows;
    }
  ASSERT_GT(flow_rows, 5);
  std::printf("default, 6 ms: fluid force on the grains %.4f x dp A over %d flow rows\n", ratio_sum / flow_rows,
              flow_rows);
  EXPECT_NEAR(ratio_sum / flow_rows, 1.0, 0.15);
  const auto& em = ts["eroded_mass_kg"];
  ASSERT_GT(em.size(), 10u);
  for (std::size_t k = 1; k < em.size(); ++k) EXPECT_GE(em[k], em[k - 1]) << "eroded mass decreased at row " << k;
  for (std::size_t k = 0; k < em.size(); ++k) {
    // CSV values carry 10 significant digits: relative 1e-9.
    EXPECT_NEAR(ts["m_e_fines"][k], em[k] / m0_fines, 1e-9 * em[k] / m0_fines) << k;  // M_e / (M_e + M_u) = M_e / M_0 fines
    EXPECT_NEAR(ts["m_e_total"][k], em[k] / m0_all, 1e-9 * em[k] / m0_all) << k;      // M_e / M_0
    EXPECT_EQ(ts["fines_left"][k] + ts["eroded_count"][k], n_fine) << k;
    EXPECT_LT(ts["mass_balance_error"][k], 1e-9) << "fluid mass balance, row " << k;
  }

  // The eroded-particle log: every eroded fine, once, with the masses of the time series.
  Columns log = read_csv(out / "eroded.csv");
  double logged = 0;
  std::size_t fines = 0;
  for (std::size_t k = 0; k < log["id"].size(); ++k)
    if (log["kind"][k] == 1) {
      logged += log["mass_kg"][k];
      ++fines;
    }
  std::printf("default, 6 ms: %zu fines eroded, m_e = %.4g (fines), %.4g (total)\n", fines, em.back() / m0_fines,
              em.back() / m0_all);
  EXPECT_GT(fines, 0u) << "no fine left through the plate";
  EXPECT_NEAR(logged, em.back(), 1e-9 * em.back());  // CSV values carry 10 digits
  EXPECT_EQ(static_cast<double>(fines), ts["eroded_count"].back());
  EXPECT_NEAR(json_number(summary, "m_e_fines"), logged / m0_fines, 1e-9 * logged / m0_fines);
  EXPECT_NEAR(json_number(summary, "m_e_total"), logged / m0_all, 1e-9 * logged / m0_all);
  std::vector<double> ids = log["id"];
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end()) << "a particle logged twice";

  // Layer shares sum to 1 at every output time.
  Columns layers = read_csv(out / "layers.csv");
  ASSERT_EQ(layers["time_s"].size(), 5 * ts["time_s"].size());
  for (std::size_t k = 0; k < layers["time_s"].size(); k += 5) {
    double sum = 0;
    for (std::size_t l = 0; l < 5; ++l) {
      EXPECT_EQ(layers["layer"][k + l], static_cast<double>(l + 1));
      sum += layers["fines_share"][k + l];
    }
    EXPECT_NEAR(sum, 1.0, 1e-9) << "t = " << layers["time_s"][k];
  }
}

// V9: with dp = 0 the water stays still and fines leave only as gravity
// drains them through the holes: no more than with the flow on.
TEST(SuffusionRun, V9StillWaterErodesNoMoreThanGravityDrains) {
  const fs::path still = fresh_dir("suffusion_v9_still"), flow = fresh_dir("suffusion_v9_flow");
  const Result a = run(kCli + kShort + " --set flow.gradient=0 --out " + still.string());
  ASSERT_EQ(a.code, 0) << a.output;
  const Result b = run(kCli + kShort + " --out " + flow.string());
  ASSERT_EQ(b.code, 0) << b.output;
  Columns ts = read_csv(still / "timeseries.csv");
  double vmax = 0;
  for (double v : ts["fluid_velocity_mean_m_s"]) vmax = std::max(vmax, v);
  // Still water at the boundaries: no pressure difference. The water inside
  // moves only as the pore volumes change (the settling specimen expels it;
  // those changes are carried across rebuilds since issue 12): bounded by the
  // grains' own speeds, which the grown specimen's release of growth stresses
  // (issue 13) makes large in this short run. Measured: up to 0.11 m/s.
  std::printf("V9: largest mean fluid speed with dp = 0: %.3g m/s\n", vmax);
  EXPECT_LT(vmax, 1.0) << "mean fluid speed with dp = 0";
  for (double dp : ts["dp_Pa"]) EXPECT_EQ(dp, 0.0);
  const double n_still = ts["eroded_count"].back();
  const double n_flow = read_csv(flow / "timeseries.csv")["eroded_count"].back();
  std::printf("V9: %g fines drained by gravity alone with dp = 0 (6 ms), %g with i = 5\n", n_still, n_flow);
  EXPECT_LE(n_still, n_flow);
}

TEST(SuffusionRun, RestartFromACheckpointEndsInTheUninterruptedState) {
  const fs::path whole = fresh_dir("suffusion_whole"), cut = fresh_dir("suffusion_cut");
  const std::string ck = " --set run.checkpoint_steps=20000";
  const Result a = run(kCli + kShort + ck + " --out " + whole.string());
  ASSERT_EQ(a.code, 0) << a.output;
  const Result b = run(kCli + kShort + ck + " --stop-after-steps 45000 --out " + cut.string());
  ASSERT_EQ(b.code, 0) << b.output;
  EXPECT_FALSE(fs::exists(cut / "summary.json"));  // interrupted: no final outputs
  std::vector<std::string> ckpts;
  for (const auto& e : fs::directory_iterator(cut / "checkpoints")) ckpts.push_back(e.path().string());
  std::sort(ckpts.begin(), ckpts.end());
  ASSERT_FALSE(ckpts.empty());
  EXPECT_NE(ckpts.back().find("step-000000040000.ckpt"), std::string::npos) << ckpts.back();
  const Result c = run(kCli + " run --restart " + ckpts.back() + " --out " + cut.string());
  ASSERT_EQ(c.code, 0) << c.output;

  // Everything but the wall-clock columns is identical.
  Columns x = read_csv(whole / "timeseries.csv"), y = read_csv(cut / "timeseries.csv");
  ASSERT_EQ(x["time_s"].size(), y["time_s"].size());
  ASSERT_TRUE(same_rows(x, y));
  for (const char* f : {"eroded.csv", "layers.csv", "vtk/particles.pvd", "vtk/fluid.pvd"})
    EXPECT_EQ(slurp(whole / f), slurp(cut / f)) << f;
  // The last snapshot: every particle array, bit for bit (as printed).
  std::string last;
  for (const auto& e : fs::directory_iterator(whole / "vtk"))
    if (e.path().filename().string().rfind("particles_", 0) == 0) last = std::max(last, e.path().filename().string());
  EXPECT_EQ(slurp(whole / "vtk" / last), slurp(cut / "vtk" / last)) << last;

  // Issue 18: SIGTERM (here 1 s after the run's first row, whatever the
  // machine's speed: a signal while the specimen is built stops the run at
  // once, StopSignal.*) ends the run at its next fluid step with a checkpoint,
  // summary.json "complete": false and exit 143; `--restart` alone then
  // continues in the same directory to the uninterrupted run's end.
  const fs::path sig = fresh_dir("suffusion_sigterm");
  std::ofstream(sig.string() + ".sh") << kCli + kShort + ck + " --out " + sig.string() + " > " + sig.string() +
                                             ".log 2>&1 &\np=$!\nfor i in $(seq 1 6000); do [ \"$(wc -l < " + sig.string() +
                                             "/timeseries.csv 2>/dev/null || echo 0)\" -ge 2 ] && break; sleep 0.1; done\n"
                                             "sleep 1\nkill -TERM $p\nwait $p\n";
  const Result s = run("bash " + sig.string() + ".sh");
  const std::string log = slurp(sig.string() + ".log");
  if (s.code == 0) GTEST_SKIP() << "the run ended before the signal (a fast machine): " << log;
  ASSERT_EQ(s.code, 143) << log;
  EXPECT_NE(log.find("stopped by SIGTERM"), std::string::npos) << log;
  const std::string summary = slurp(sig / "summary.json");
  EXPECT_NE(summary.find("\"complete\": false"), std::string::npos) << summary;
  EXPECT_NE(summary.find("stopped by SIGTERM"), std::string::npos) << summary;
  std::vector<std::string> sc;
  for (const auto& e : fs::directory_iterator(sig / "checkpoints")) sc.push_back(e.path().string());
  std::sort(sc.begin(), sc.end());
  ASSERT_FALSE(sc.empty());
  const Result r = run(kCli + " run --restart " + sc.back());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(slurp(sig / "summary.json").find("\"complete\": true"), std::string::npos);
  Columns z = read_csv(sig / "timeseries.csv");
  ASSERT_EQ(x["time_s"].size(), z["time_s"].size());
  ASSERT_TRUE(same_rows(x, z));
  EXPECT_EQ(slurp(whole / "eroded.csv"), slurp(sig / "eroded.csv"));
}

TEST(SuffusionRun, BadOverridesAndRestartsAreNamed) {
  const fs::path out = fresh_dir("suffusion_bad");
  Result r = run(kCli + " run --set flow.gradient --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("KEY=VALUE"), std::string::npos) << r.output;
  r = run(kCli + " run --set flow.schedule=sometimes --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("flow.schedule"), std::string::npos) << r.output;
  const fs::path junk = out / "junk.ckpt";
  fs::create_directories(out);
  std::FILE* f = std::fopen(junk.c_str(), "w");
  std::fputs("not a checkpoint", f);
  std::fclose(f);
  r = run(kCli + " run --restart " + junk.string() + " --out " + out.string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find(junk.string()), std::string::npos) << r.output;
}

// Issue 15 (V12 on the default): [confinement] consolidates the specimen by
// servo walls to p' = 100 kPa (isotropic), and the servo holds the stress on
// the top platen and the sides through the run, flow included (i = 5 from
// 2 ms, fines leaving through the plate): within 2 % at the end of the
// consolidation, within 5 % on every row of the run.
TEST(SuffusionRun, ConfinedSpecimenIsConsolidatedAndTheServoHoldsTheStress) {
  const fs::path out = fresh_dir("suffusion_confined");
  const double p = 1e5;
  const fs::path cache = fresh_dir("suffusion_confined_cache");  // the later runs take the consolidated specimen
  const std::string confined = " run --set 'run.duration=\"3 ms\"' --set run.plots=false --set "
                               "'confinement.stress=\"100 kPa\"' --set run.checkpoint_steps=20000 --specimen-cache " +
                               cache.string();
  const Result r = run(kCli + confined + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string spec = slurp(out / "specimen" / "summary.json");
  EXPECT_NE(spec.find("\"consolidated\": true"), std::string::npos) << spec;
  EXPECT_NEAR(json_number(spec, "consolidation_axial_stress_Pa") / p, 1.0, 0.02);
  EXPECT_NEAR(json_number(spec, "consolidation_lateral_stress_Pa") / p, 1.0, 0.02);
  Columns ts = read_csv(out / "timeseries.csv");
  // The specimen's report counts the contacts the run starts with (its
  // first row), also where fines fell through the plate in the last window.
  EXPECT_NEAR(json_number(spec, "coordination_number"), ts["coordination"].front(), 1e-6);
  const auto& axial = ts["wall_stress_axial_Pa"];
  const auto& lateral = ts["wall_stress_lateral_Pa"];
  ASSERT_GT(axial.size(), 5u);
  double worst = 0;
  for (std::size_t k = 0; k < axial.size(); ++k) {
    EXPECT_NEAR(axial[k] / p, 1.0, 0.05) << "row " << k;
    EXPECT_NEAR(lateral[k] / p, 1.0, 0.05) << "row " << k;
    worst = std::max({worst, std::abs(axial[k] / p - 1), std::abs(lateral[k] / p - 1)});
  }
  std::printf("confined default: largest wall stress error over the run %.4f (volumetric strain at the end %.3e)\n",
              worst, ts["wall_volumetric_strain"].back());
  // V12's hold on the rows' means over the steps since the last row: within
  // 2 %; the first row's is its own step's stress.
  const auto& axial_mean = ts["wall_stress_axial_mean_Pa"];
  const auto& lateral_mean = ts["wall_stress_lateral_mean_Pa"];
  ASSERT_EQ(axial_mean.size(), axial.size());
  EXPECT_EQ(axial_mean.front(), axial.front());
  EXPECT_EQ(lateral_mean.front(), lateral.front());
  double worst_axial = 0, worst_lateral = 0;
  for (std::size_t k = 1; k < axial_mean.size(); ++k) {
    EXPECT_NEAR(axial_mean[k] / p, 1.0, 0.02) << "row " << k;
    EXPECT_NEAR(lateral_mean[k] / p, 1.0, 0.02) << "row " << k;
    worst_axial = std::max(worst_axial, std::abs(axial_mean[k] / p - 1));
    worst_lateral = std::max(worst_lateral, std::abs(lateral_mean[k] / p - 1));
  }
  // The gradient is over the consolidated specimen, platen to base: dp = i
  // rho g h with h the platen's height, not the container's height H (2.5-7
  // % more on S4 at 100 kPa; here h is 2.5e-6 below H, which the tolerance
  // still tells apart). height_m is the skeleton's top, above the platen by
  // the overlaps of its contacts (4e-7 of h here).
  const std::string summary = slurp(out / "summary.json");
  const double rho_g = json_number(summary, "fluid_density") * 9.81;
  const auto& grad = ts["gradient"];
  const auto& dp = ts["dp_Pa"];
  const auto& h = ts["height_m"];
  std::size_t flowing = 0;
  for (std::size_t k = 0; k < dp.size(); ++k) {
    if (grad[k] <= 0) continue;
    ++flowing;
    EXPECT_NEAR(dp[k] / (grad[k] * rho_g * h[k]), 1.0, 1e-6) << "row " << k;
  }
  EXPECT_GT(flowing, 2u);
  EXPECT_GT(1.0 - h.back() / 0.012, 1e-6);  // the container's height: [container] size z
  // The water loses dp A over the walls' section and the grains take it
  // (fluid following the walls): every flowing row within 2 % (measured:
  // 0.9998-1.0006).
  for (std::size_t k = 0; k < dp.size(); ++k)
    if (ts["seepage_force_N"][k] > 0)
      EXPECT_NEAR((ts["fluid_force_coarse_N"][k] + ts["fluid_force_fines_N"][k]) / ts["seepage_force_N"][k], 1.0, 0.02)
          << "row " << k;
  EXPECT_NEAR(json_number(summary, "specimen_length") / h.back(), 1.0, 1e-3);
  // summary.json's V12 figures are the rows' (to the CSV's digits).
  EXPECT_EQ(json_number(summary, "confinement_stress_Pa"), p);
  EXPECT_NEAR(json_number(summary, "wall_stress_axial_max_error"), worst_axial, 1e-8);
  EXPECT_NEAR(json_number(summary, "wall_stress_lateral_max_error"), worst_lateral, 1e-8);
  EXPECT_NE(summary.find("\"wall_stress_axial_max_error\": \"1\""), std::string::npos) << summary;  // its unit
  // A restart continues with the fluid boundary the walls had (the
  // checkpoint's container, not the scenario's): the same rows, bit for bit.
  const fs::path cut = fresh_dir("suffusion_confined_cut");
  const Result c1 = run(kCli + confined + " --stop-after-steps 45000 --out " + cut.string());
  ASSERT_EQ(c1.code, 0) << c1.output;
  const std::string ck = newest_checkpoint(cut);
  ASSERT_FALSE(ck.empty());
  const Result c2 = run(kCli + " run --restart " + ck + " --out " + cut.string());
  ASSERT_EQ(c2.code, 0) << c2.output;
  Columns y = read_csv(cut / "timeseries.csv");
  ASSERT_EQ(ts["time_s"].size(), y["time_s"].size());
  ASSERT_TRUE(same_rows(ts, y));
  // With a row after every step each row's mean is that step's stress: the
  // sums start again after each row.
  const fs::path every = fresh_dir("suffusion_confined_every");
  const Result ev = run(kCli + confined + " --set 'run.monitor_interval=\"5e-8 s\"' --stop-after-steps 30 --out " +
                        every.string());
  ASSERT_EQ(ev.code, 0) << ev.output;
  Columns w = read_csv(every / "timeseries.csv");
  ASSERT_GE(w["time_s"].size(), 30u);
  for (std::size_t k = 0; k < w["time_s"].size(); ++k) {
    EXPECT_EQ(w["wall_stress_axial_mean_Pa"][k], w["wall_stress_axial_Pa"][k]) << "row " << k;
    EXPECT_EQ(w["wall_stress_lateral_mean_Pa"][k], w["wall_stress_lateral_Pa"][k]) << "row " << k;
  }
  // Bad input names the key and its range.
  const Result bad = run(kCli + " run --set 'confinement.stress=\"-5 kPa\"' --out " + out.string());
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("confinement.stress"), std::string::npos) << bad.output;
}

}  // namespace
