// End to end through the CLI: a DEM run writes the run directory of docs/file-formats.md,
// a DEM run interrupted and restarted from a checkpoint ends in the state of
// the uninterrupted run, its VTK files read back with VTK's own reader, and
// bad input exits with 2 and a message naming the file and the key.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <fmt/format.h>

#include "cli_util.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

using namespace dfmdem::testing;

TEST(Cli, VersionAndHelp) {
  const Result v = run(std::string(DFMDEM_CLI) + " --version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.output.find("dfmdem 0."), std::string::npos) << v.output;
  const Result h = run(std::string(DFMDEM_CLI) + " --help");
  EXPECT_EQ(h.code, 0);
  for (const char* sub : {"run", "specimen", "bench", "plot"})
    EXPECT_NE(h.output.find(sub), std::string::npos) << sub;
}

TEST(Cli, DemRunWritesTheRunDirectory) {
  const fs::path out = fresh_dir("dem");
  const Result r = run(std::string(DFMDEM_CLI) +
                       " run " DFMDEM_SOURCE_DIR "/tests/data/dem-tiny.toml --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"summary.json", "timeseries.csv", "layers.csv", "vtk/particles.pvd",
                        "vtk/walls.pvd", "vtk/particles_00000.vtu"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const std::string summary = slurp(out / "summary.json");
  for (const char* key : {"\"porosity\"", "\"fines_content\"", "\"count_coarse\": 20",
                          "\"count_fine\": 200", "\"steps\"", "\"sim_time\"", "\"wall_time\"",
                          "\"threads\"", "\"seed\": 3", "\"dfmdem_version\"", "\"run_id\"", "\"started_utc\"",
                          "\"written_utc\"", "\"host\"", "\"command_line\"", "\"git_commit\"", "\"scenario_fnv1a64\""})
    EXPECT_NE(summary.find(key), std::string::npos) << key << " missing in\n" << summary;
  // git_commit names the sources built (stamped at build time): HEAD, with
  // -dirty-<8 hex digits of the SHA-1 of `git diff HEAD`, documentation
  // aside> where tracked files differ from it; "unknown" outside a checkout.
  {
    const std::string tag = "\"git_commit\": \"";
    const std::size_t at = summary.find(tag);
    ASSERT_NE(at, std::string::npos);
    const std::string got = summary.substr(at + tag.size(), summary.find('"', at + tag.size()) - at - tag.size());
    const std::string git = "git -C " DFMDEM_SOURCE_DIR;
    const Result head = run(git + " rev-parse --short=12 HEAD");
    if (head.code != 0) {
      EXPECT_EQ(got, "unknown");
    } else {
      std::string want = head.output.substr(0, head.output.find('\n'));
      const std::string diff = git + " diff HEAD -- . ':(exclude)docs' ':(exclude)*.md'";
      if (std::stol(run(diff + " | wc -c").output) > 0)
        want += "-dirty-" + run(diff + " | sha1sum | cut -c1-8").output.substr(0, 8);
      EXPECT_EQ(got, want);
    }
  }
  const std::string ts = slurp(out / "timeseries.csv");
  EXPECT_EQ(ts.rfind("time_s,step,", 0), 0u);
  EXPECT_GE(std::count(ts.begin(), ts.end(), '\n'),
            11);  // header + 5 ms / 0.5 ms rows (+ first and last)
  // No temporary files are left behind (atomic writes).
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

// dem-tiny runs 207,722 steps: checkpoints at 50,000 and 100,000, cut at 120,000.
TEST(DemRun, RestartFromACheckpointEndsInTheUninterruptedState) {
  const fs::path whole = fresh_dir("dem_whole"), cut = fresh_dir("dem_cut");
  const std::string cmd = std::string(DFMDEM_CLI) + " run " DFMDEM_SOURCE_DIR
                                                    "/tests/data/dem-tiny.toml --set run.checkpoint_steps=50000";
  const Result a = run(cmd + " --out " + whole.string());
  ASSERT_EQ(a.code, 0) << a.output;
  const Result b = run(cmd + " --stop-after-steps 120000 --out " + cut.string());
  ASSERT_EQ(b.code, 0) << b.output;
  EXPECT_FALSE(fs::exists(cut / "summary.json"));  // interrupted: no final outputs
  std::vector<std::string> ckpts;
  for (const auto& e : fs::directory_iterator(cut / "checkpoints")) ckpts.push_back(e.path().string());
  std::sort(ckpts.begin(), ckpts.end());
  ASSERT_EQ(ckpts.size(), 2u);  // checkpoint_keep = 2
  EXPECT_NE(ckpts.back().find("step-000000100000.ckpt"), std::string::npos) << ckpts.back();
  // Issue 18: neither a new run nor a restart of another run's checkpoint
  // may touch the run directory (exit 2, the files byte for byte as they were).
  const std::string ts_before = slurp(cut / "timeseries.csv");
  const Result again = run(cmd + " --out " + cut.string());
  EXPECT_EQ(again.code, 2) << again.output;
  EXPECT_NE(again.output.find("is not empty"), std::string::npos) << again.output;
  const fs::path other = fresh_dir("dem_other");
  const Result d = run(cmd + " --stop-after-steps 60000 --out " + other.string());
  ASSERT_EQ(d.code, 0) << d.output;
  const std::string other_ts = slurp(other / "timeseries.csv");
  const Result foreign = run(std::string(DFMDEM_CLI) + " run --restart " + ckpts.back() + " --out " + other.string());
  EXPECT_EQ(foreign.code, 2) << foreign.output;
  EXPECT_NE(foreign.output.find("belongs to run"), std::string::npos) << foreign.output;
  EXPECT_EQ(slurp(other / "timeseries.csv"), other_ts);
  EXPECT_EQ(slurp(cut / "timeseries.csv"), ts_before);
  // --restart alone continues in the checkpoint's own run directory.
  const Result c = run(std::string(DFMDEM_CLI) + " run --restart " + ckpts.back());
  ASSERT_EQ(c.code, 0) << c.output;
  EXPECT_NE(c.output.find("restarting from"), std::string::npos) << c.output;

  // Everything but the wall-clock columns is identical.
  Columns x = read_csv(whole / "timeseries.csv"), y = read_csv(cut / "timeseries.csv");
  ASSERT_EQ(x["time_s"].size(), y["time_s"].size());
  for (const auto& [name, col] : x) {
    if (name == "wall_s") continue;
    for (std::size_t k = 0; k < col.size(); ++k) {
      if (!(std::isnan(col[k]) && std::isnan(y[name][k]))) ASSERT_EQ(col[k], y[name][k]) << name << " row " << k;
    }
  }
  for (const char* f : {"layers.csv", "vtk/particles.pvd", "vtk/contacts.pvd", "vtk/walls.pvd"})
    EXPECT_EQ(slurp(whole / f), slurp(cut / f)) << f;
  // The last snapshot: every particle array, bit for bit (as printed).
  std::string last;
  for (const auto& e : fs::directory_iterator(whole / "vtk"))
    if (e.path().filename().string().rfind("particles_", 0) == 0) last = std::max(last, e.path().filename().string());
  ASSERT_FALSE(last.empty());
  EXPECT_EQ(slurp(whole / "vtk" / last), slurp(cut / "vtk" / last)) << last;
  EXPECT_EQ(slurp(whole / "vtk" / ("contacts_" + last.substr(10))), slurp(cut / "vtk" / ("contacts_" + last.substr(10))));
  const std::string s = slurp(cut / "summary.json");
  EXPECT_EQ(json_number(slurp(whole / "summary.json"), "steps"), json_number(s, "steps"));
  EXPECT_EQ(json_number(slurp(whole / "summary.json"), "kinetic_energy_J"), json_number(s, "kinetic_energy_J"));
}

TEST(Cli, VtkFilesReadBackWithVtk) {
  const fs::path out = fresh_dir("vtk");
  ASSERT_EQ(run(std::string(DFMDEM_CLI) +
                " run " DFMDEM_SOURCE_DIR "/tests/data/dem-tiny.toml --out " + out.string())
                .code,
            0);
  const std::string script =
      "import vtk, sys\n"
      "r = vtk.vtkXMLUnstructuredGridReader(); r.SetFileName(sys.argv[1]); r.Update()\n"
      "g = r.GetOutput(); pd = g.GetPointData()\n"
      "names = sorted(pd.GetArrayName(k) for k in range(pd.GetNumberOfArrays()))\n"
      "print(g.GetNumberOfPoints(), ' '.join(names))\n"
      "w = vtk.vtkXMLUnstructuredGridReader(); w.SetFileName(sys.argv[2]); w.Update()\n"
      "print('walls', w.GetOutput().GetNumberOfCells())\n";
  const fs::path py = out / "read_vtk.py";
  std::ofstream(py) << script;
  const Result r = run(std::string(DFMDEM_PYTHON) + " " + py.string() + " " +
                       (out / "vtk/particles_00001.vtu").string() + " " +
                       (out / "vtk/walls_00001.vtu").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("220 angular_velocity_rad_s force_N id kind material radius_m velocity_m_s"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("walls 6"), std::string::npos) << r.output;
}

TEST(Cli, BadInputExitsWithTwoAndNamesTheKey) {
  const fs::path dir = fresh_dir("bad");
  fs::create_directories(dir);
  std::string text = slurp(DFMDEM_SOURCE_DIR "/tests/data/dem-tiny.toml");
  text.replace(text.find("friction = 0.5"), 14, "friction = -1");
  std::ofstream(dir / "bad.toml") << text;
  Result r = run(std::string(DFMDEM_CLI) + " run " + (dir / "bad.toml").string() + " --out " +
                 (dir / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(
      r.output.find(
          "bad.toml: key 'materials[0].friction': value -1 is outside the allowed range [0, 10]"),
      std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));  // nothing written on bad input

  text = slurp(DFMDEM_SOURCE_DIR "/tests/data/dem-tiny.toml");
  text.replace(text.find("[dem]"), 5, "[dem]\ntimestep = 1");
  std::ofstream(dir / "typo.toml") << text;
  r = run(std::string(DFMDEM_CLI) + " run " + (dir / "typo.toml").string() + " --out " +
          (dir / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("key 'dem.timestep': unknown key"), std::string::npos) << r.output;

  text = slurp(DFMDEM_SOURCE_DIR "/tests/data/dem-tiny.toml");
  text.replace(text.find("dt = \"auto\""), 11, "dt = \"1e-5 s\"");
  std::ofstream(dir / "dt.toml") << text;
  r = run(std::string(DFMDEM_CLI) + " run " + (dir / "dt.toml").string() + " --out " +
          (dir / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("exceeds the stability limit"), std::string::npos) << r.output;

  r = run(std::string(DFMDEM_CLI) + " run /nonexistent.toml --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("/nonexistent.toml"), std::string::npos);
}

TEST(Cli, BenchDemPrintsTheProtocolResultLine) {
  const Result r = run(std::string(DFMDEM_CLI) +
                       " bench dem --packing " DFMDEM_BENCH_DIR
                       "/packing-ch3.txt --steps 200 --threads 1 --box 0.01 0.01 0.02");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("RESULT tool=dfmdem threads=1 N=4735 steps=200 loop_s="),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(" pstep_per_s="), std::string::npos);
  EXPECT_NE(r.output.find(" contacts="), std::string::npos);
}

TEST(Cli, DescribeListsTheKeysWithUnitsAndRanges) {
  const Result all = run(std::string(DFMDEM_CLI) + " describe");
  ASSERT_EQ(all.code, 0) << all.output;
  for (const char* s : {"[simulation]", "[container]", "[[materials]]", "[dem]", "[run]", "[fluid]", "damping",
                        "as a fraction of optimal", "damping_form"})
    EXPECT_NE(all.output.find(s), std::string::npos) << s;
  const Result dem = run(std::string(DFMDEM_CLI) + " describe dem");
  ASSERT_EQ(dem.code, 0);
  EXPECT_EQ(dem.output.find("[container]"), std::string::npos);
  EXPECT_NE(dem.output.find("skin"), std::string::npos);
  EXPECT_EQ(run(std::string(DFMDEM_CLI) + " describe nosuchsection").code, 2);
  // Keys read only for some values of others are listed too, with their true defaults.
  for (const char* s : {"coarse_material", "fine_material", "cut", "packing", "kn / 2", "duration / 100",
                        "[[grading.class]]", "[[run.region]]", "[column]"})
    EXPECT_NE(all.output.find(s), std::string::npos) << s;
  EXPECT_EQ(all.output.find("default 225000000"), std::string::npos);
}

TEST(Cli, BenchCoupledPrintsItsResultLine) {
  const Result r = run(std::string(DFMDEM_CLI) + " bench coupled --packing " DFMDEM_BENCH_DIR
                       "/packing-ch3.txt --steps 20 --remesh-every 10 --fluid-every 10 --box 0.01 0.01 0.02");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("RESULT tool=dfmdem kind=coupled N=4735 steps=20 loop_s="), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" ms_per_step="), std::string::npos);
  EXPECT_NE(r.output.find("2 fluid steps (2 rebuilds)"), std::string::npos) << r.output;
}

}  // namespace

namespace dfmdem {
namespace {

// Issue 18, item 6-7: what is named as the scenario, and --set indices, are
// checked and said as bad input (exit 2), not "container.size missing",
// "stoul" or a blocked read.
TEST(Cli, BadScenarioPathsAndOverrideIndicesAreNamed) {
  const fs::path dir = fresh_dir("bad_paths");
  fs::create_directories(dir / "a_directory");
  std::ofstream(dir / "empty.toml").close();
  const std::string fifo = (dir / "fifo.toml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string cli = std::string(DFMDEM_CLI);
  const std::string out = " --out " + (dir / "run").string();
  struct Case {
    std::string args, says;
  };
  for (const Case& c : std::vector<Case>{
           {" run " + (dir / "a_directory").string(), "is a directory, not a scenario file"},
           {" run " + (dir / "empty.toml").string(), "is empty"},
           {" run " + fifo, "is not a regular file"},
           {" run " + (dir / "missing.toml").string(), "does not exist"},
           {" specimen " + (dir / "a_directory").string(), "is a directory"},
           {" run --set 'materials[x].kn=1e8'", "must be a whole number"},
           {" run --set 'materials[99999999999999999999].kn=1e8'", "must be a whole number"},
           {" run --set 'materials[7].kn=1e8'", "has no table entry 7"},
           // Budgets, before anything is built or written: a snapshot every
           // 1e-12 s (1.7 GB in two minutes before), a 1 m box of 1.7 mm grains.
           {" run --set 'run.vtk_interval=\"1e-12 s\"'", "above [run] max_output_gb = 20"},
           {" run --set 'container.size=[\"1 m\", \"1 m\", \"1 m\"]'", "above [run] max_particles"},
           {" run --set run.max_memory_gb=0.001", "GB of memory (1.84e+03 particles), above [run] max_memory_gb = 0.001"},
           // A cloud that cannot be placed (it tried for 53 s before).
           {" run " DFMDEM_SOURCE_DIR "/examples/01_dem_settling/scenario.toml --set 'cloud[0].count=100000'",
            "random placement jams near 0.38"},
       }) {
    const Result r = run("timeout 20 " + cli + c.args + out);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << c.args << "\n" << r.output;
  }
}

}  // namespace
}  // namespace dfmdem

namespace dfmdem {
namespace {

// Issue 18: kill -9 at 20 random points of a short DEM run (0.3 s of wall
// time; checkpoints every 20,000 of its 207,722 steps), then SIGTERM at 10
// more. Each killed run is continued from its newest checkpoint (`--restart`
// alone), or started over with --overwrite when it died before its first; a
// run stopped by SIGTERM has said "complete": false and left a checkpoint.
// Every one ends in the uninterrupted run's state: every column but the wall
// clock, layers.csv and the .pvd series byte for byte. The points are drawn
// from a fixed sequence (the same each run of the test), as shares of the
// uninterrupted run's wall time.
TEST(DemRun, KilledAnywhereItContinuesToTheSameEnd) {
  const std::string cmd = std::string(DFMDEM_CLI) + " run " DFMDEM_SOURCE_DIR
                                                    "/tests/data/dem-tiny.toml --set run.checkpoint_steps=20000";
  const fs::path whole = fresh_dir("kill_whole");
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run(cmd + " --out " + whole.string()).code, 0);
  // The points scale with the uninterrupted run's wall time (about 0.3 s
  // here; ten times that under ASan), so the sweep falls between the
  // checkpoints on any machine.
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Columns x = read_csv(whole / "timeseries.csv");
  std::uint64_t lcg = 12345;
  auto uniform = [&] {  // Knuth's MMIX LCG, top 53 bits
    lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(lcg >> 11) * 0x1.0p-53;
  };
  int restarted = 0, killed = 0, stopped = 0;
  for (int k = 0; k < 30; ++k) {
    const bool term = k >= 20;  // the last ten: SIGTERM
    const double at = (term ? 0.27 + 0.67 * uniform() : 0.03 + 1.0 * uniform()) * wall;
    const fs::path dir = fresh_dir("kill_" + std::to_string(k));
    const Result a =
        run(fmt::format("timeout -s {} {:.3f} {} --out {}", term ? "TERM" : "KILL", at, cmd, dir.string()));
    killed += !term && a.code != 0;
    const std::string newest = newest_checkpoint(dir);
    const bool said_incomplete = summary_says_incomplete(dir);
    // The run had begun (its first row written: the stop handlers were in place; a signal before them ends
    // the process by default, as on a slow machine under ASan).
    const bool began = fs::exists(dir / "timeseries.csv") && slurp(dir / "timeseries.csv").find('\n') != std::string::npos &&
                       slurp(dir / "timeseries.csv").find('\n') + 1 < slurp(dir / "timeseries.csv").size();
    if (term && a.code != 0 && began) {  // stopped (not already done): a summary that says so, and a checkpoint
      EXPECT_TRUE(said_incomplete) << "SIGTERM point " << k << " at " << at << " s: " << a.output;
      EXPECT_FALSE(newest.empty()) << "SIGTERM point " << k;
      stopped += said_incomplete;
    }
    if (!fs::exists(dir / "summary.json") || said_incomplete) {
      const Result b = newest.empty() ? run(cmd + " --overwrite --out " + dir.string())
                                      : run(std::string(DFMDEM_CLI) + " run --restart " + newest);
      ASSERT_EQ(b.code, 0) << "kill point " << k << ": " << b.output;
      restarted += !newest.empty();
    }
    const Columns y = read_csv(dir / "timeseries.csv");
    ASSERT_EQ(x.at("time_s").size(), y.at("time_s").size()) << "kill point " << k;
    for (const auto& [name, col] : x) {
      if (name == "wall_s") continue;
      for (std::size_t r = 0; r < col.size(); ++r)
        if (!(std::isnan(col[r]) && std::isnan(y.at(name)[r])))
          ASSERT_EQ(col[r], y.at(name)[r]) << "kill point " << k << ", " << name << " row " << r;
    }
    for (const char* f : {"layers.csv", "vtk/particles.pvd", "vtk/contacts.pvd"})
      EXPECT_EQ(slurp(whole / f), slurp(dir / f)) << "kill point " << k << ": " << f;
  }
  std::printf("kill -9: %d of 20 runs killed; SIGTERM: %d of 10 stopped with a checkpoint; %d continued from one\n",
              killed, stopped, restarted);
  EXPECT_GT(restarted, 4);  // the sweep must hit the run between checkpoints, not only before or after it
  EXPECT_GT(stopped, 2);
}

}  // namespace
}  // namespace dfmdem

// run.log (issue 18): the run's console, kept in its directory; a restart appends to it.
namespace {
TEST(Cli, RunLogHoldsTheConsoleAndARestartAppends) {
  using namespace dfmdem::testing;
  const fs::path out = fresh_dir("runlog");
  const std::string cmd = std::string(DFMDEM_CLI) + " run " DFMDEM_SOURCE_DIR "/tests/data/dem-tiny.toml --out " +
                          out.string() + " --set run.checkpoint_steps=4000 --set 'run.duration=\"1 ms\"'";
  const Result cut = run(cmd + " --stop-after-steps 6000");
  const std::string first = slurp(out / "run.log");
  EXPECT_EQ(first, cut.output);  // every line the console showed, in order
  EXPECT_NE(first.find("tiny"), std::string::npos) << first;
  std::vector<fs::path> ckpts;
  for (const auto& e : fs::directory_iterator(out / "checkpoints")) ckpts.push_back(e.path());
  ASSERT_FALSE(ckpts.empty());
  std::sort(ckpts.begin(), ckpts.end());
  const Result more = run(std::string(DFMDEM_CLI) + " run --restart " + ckpts.back().string());
  ASSERT_EQ(more.code, 0) << more.output;
  EXPECT_EQ(slurp(out / "run.log"), first + more.output);
}
}  // namespace
