// Issue 18's table of faults (docs/reliability.md "The table"): files, flags,
// keys, signals, disk and concurrency, each with its exit code (docs/file-formats.md: 0
// done, 1 runtime failure, 2 bad input) and the words of its message. One
// test runs them all; with DFMDEM_TABLE_OUT set it also writes the table
// (case, command, exit code, the message's last line) as markdown there.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "cli_util.hpp"

namespace {

using namespace dfmdem::testing;

struct Fault {
  std::string group, name, args;  // args: after "dfmdem" ({D}: the scratch folder), or a shell line starting with "sh:"
  int code;
  std::string says;
};

std::string expand(std::string s, const std::string& dir) {
  for (std::size_t at; (at = s.find("{D}")) != std::string::npos;) s.replace(at, 3, dir);
  return s;
}

std::string last_line(const std::string& out) {
  std::string last, line;
  for (std::size_t a = 0; a < out.size();) {
    const std::size_t b = out.find('\n', a);
    line = out.substr(a, b == std::string::npos ? std::string::npos : b - a);
    if (!line.empty() && line.rfind("Run with --help", 0) != 0) last = line;
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return last;
}

TEST(BadInput, EveryFaultOfTheTableExitsAsTheContractSays) {
  const fs::path dir = fresh_dir("fault_table");
  fs::create_directories(dir / "adir");
  fs::create_directories(dir / "full");
  std::ofstream(dir / "full" / "notes.txt") << "someone's notes\n";
  std::ofstream(dir / "empty.toml");
  std::ofstream(dir / "syntax.toml") << "[simulation\nkind = 1\n";
  std::ofstream(dir / "garbage.toml") << std::string("\xff\xfe\x00\x01 binary", 12);
  std::ofstream(dir / "fake.ckpt") << "not a checkpoint\n";
  fs::create_directories(dir / "x" / "checkpoints");
  std::ofstream(dir / "x" / "checkpoints" / "step-000000000001.ckpt") << "DFMDEMCK\x05";
  std::ofstream(dir / "badhead.csv") << "size,passing\n1,100\n";
  std::ofstream(dir / "nonmono.csv") << "size_mm,percent_passing\n1,50\n0.5,100\n";
  const std::string table_scenario =
      "[simulation]\nkind = \"suffusion\"\n[container]\nsize = [\"6 mm\", \"6 mm\", \"12 mm\"]\n[grading]\ntable = "
      "\"TABLE\"\ncut = \"1 mm\"\n[specimen]\nporosity = 0.4\n";
  for (const auto& [file, table] : std::vector<std::pair<std::string, std::string>>{
           {"tab_missing.toml", "nope.csv"}, {"tab_header.toml", "badhead.csv"}, {"tab_order.toml", "nonmono.csv"}}) {
    std::string t = table_scenario;
    t.replace(t.find("TABLE"), 5, table);
    std::ofstream(dir / file) << t;
  }
  std::ofstream(dir / "study_table.toml") << "[study]\nresponses = [\"m_e_total\"]\n[foo]\n";
  fs::create_directories(dir / "other_study");
  std::ofstream(dir / "other_study" / "study.toml") << "# another study\n";
  const std::string smoke = std::string(DFMDEM_SOURCE_DIR) + "/studies/smoke.toml";
  const std::string tiny = std::string(DFMDEM_SOURCE_DIR) + "/tests/data/dem-tiny.toml";
  const std::string tx = std::string(DFMDEM_SOURCE_DIR) + "/tests/data/triaxial-small.toml";
  {  // The triaxial test's scenario without its [confinement] table.
    std::string t = slurp(tx);
    const auto at = t.find("[confinement]");
    t.erase(at, t.find("[dem]") - at);
    std::ofstream(dir / "tx_noconf.toml") << t;
  }

  const std::vector<Fault> faults = {
      // Files
      {"files", "scenario missing", "run {D}/missing.toml --out {D}/o", 2, "does not exist"},
      {"files", "scenario is a directory", "run {D}/adir --out {D}/o", 2, "is a directory, not a scenario file"},
      {"files", "scenario empty", "run {D}/empty.toml --out {D}/o", 2, "is empty"},
      {"files", "TOML syntax error", "run {D}/syntax.toml --out {D}/o", 2, "syntax.toml:1:12: Error while parsing table header"},
      {"files", "binary garbage as the scenario", "run {D}/garbage.toml --out {D}/o", 2, "garbage.toml:1:"},
      {"files", "grading table missing", "run {D}/tab_missing.toml --out {D}/o", 2, "cannot open grading table {D}/nope.csv"},
      {"files", "grading table header", "run {D}/tab_header.toml --out {D}/o", 2, "header must be 'size_mm,percent_passing'"},
      {"files", "grading table sizes not increasing", "run {D}/tab_order.toml --out {D}/o", 2, "sizes must increase strictly"},
      {"files", "packing file missing", "run --set 'specimen.method=\"file\"' --set 'specimen.packing=\"nope.txt\"' --out {D}/o1", 2, "cannot open packing file nope.txt"},
      {"files", "study file missing", "study {D}/nope.toml --out {D}/s", 2, "study file {D}/nope.toml does not exist"},
      {"files", "study file with an unknown table", "study {D}/study_table.toml --out {D}/s", 2, "key 'foo': unknown table"},
      {"files", "grading file missing", "grading {D}/nope.csv", 2, "no such file or directory"},
      {"files", "grading file header", "grading {D}/badhead.csv", 2, "badhead.csv:1: header must be 'size_mm,percent_passing'"},
      {"files", "lab log missing", "lab {D}/nope.csv --diameter 0.1", 2, "nope.csv: cannot be read"},
      {"files", "compare without a run", "compare {D}/adir {D}/badhead.csv", 2, "no timeseries.csv in"},
      {"files", "restart from a file that is no checkpoint", "run --restart {D}/fake.ckpt --out {D}/o2", 2, "not a dfmdem checkpoint: expected magic 'DFMDEMCK'"},
      {"files", "restart from a truncated checkpoint", "run --restart {D}/x/checkpoints/step-000000000001.ckpt", 2, "checkpoint"},
      {"files", "restart from a checkpoint outside checkpoints/", "run --restart {D}/fake.ckpt", 2, "is not in a run's checkpoints/ folder"},
      // Flags
      {"flags", "unknown subcommand", "frobnicate", 2, "The following argument was not expected: frobnicate"},
      {"flags", "unknown option", "run --bogus", 2, "The following argument was not expected: --bogus"},
      {"flags", "--set without =", "run --set flow.gradient --out {D}/o", 2, "expected KEY=VALUE"},
      {"flags", "--set with an empty key", "run --set =5 --out {D}/o", 2, "override '=5': expected KEY=VALUE"},
      {"flags", "--set into a value", "run --set flow.gradient.x=1 --out {D}/o", 2, "'gradient' is not a table"},
      {"flags", "--restart with a scenario", "run " + tiny + " --restart {D}/fake.ckpt", 2, "give no scenario file"},
      {"flags", "--restart with --overwrite", "run --restart {D}/fake.ckpt --overwrite", 2, "--overwrite would clear it"},
      {"flags", "study --workers 0", "study " + smoke + " --out {D}/s --workers 0", 2, "--workers: Value 0 not in range 1 to 1024"},
      {"flags", "study without --out", "study " + smoke, 2, "--out DIR is required"},
      {"flags", "bench without a packing", "bench dem --steps 10", 2, "--packing is required"},
      {"flags", "describe an unknown section", "describe nosuchsection", 2, "no section 'nosuchsection'"},
      {"flags", "plot a missing directory", "plot {D}/nope", 2, "Directory does not exist"},
      // Keys
      {"keys", "misspelt key", "run --set flow.gradeint=2 --out {D}/o", 2, "unknown key (did you mean 'gradient'?"},
      {"keys", "word for a number", "run --set 'flow.gradient=\"steep\"' --out {D}/o", 2, "'steep' does not start with a number"},
      {"keys", "value out of range", "run --set specimen.porosity=0.99 --out {D}/o", 2, "outside the allowed range [0.05, 0.95]"},
      {"keys", "unit of another dimension", "run --set 'grading.class[0].d_min=\"5 Pa\"' --out {D}/o", 2, "unit 'Pa' in '5 Pa' is not a unit of m"},
      {"keys", "choice not among the allowed", "run --set 'flow.direction=\"sideways\"' --out {D}/o", 2, "must be one of \"downward\", \"upward\""},
      {"keys", "fines larger than the plate holes", "run --set 'plate.hole=\"0.2 mm\"' --out {D}/o", 2, "fines must be smaller than the plate holes"},
      {"keys", "grading fractions not summing to 1", "run --set 'grading.class[0].fraction=0.5' --out {D}/o", 2, "sum to 0.6, they must sum to 1"},
      {"keys", "d_min above d_max", "run --set 'grading.class[0].d_min=\"2 mm\"' --out {D}/o", 2, "is larger than d_max"},
      {"keys", "dp and gradient both", "run --set 'flow.dp=\"10 kPa\"' --out {D}/o", 2, "give either the hydraulic gradient or dp, not both"},
      {"keys", "step times not increasing", "run --set 'flow.schedule=\"steps\"' --set 'flow.step_times=[0.002, 0.001]' --set 'flow.step_values=[1.0, 2.0]' --out {D}/o", 2, "'flow.step_times': must increase"},
      {"keys", "steps schedule without times", "run --set 'flow.schedule=\"steps\"' --out {D}/o", 2, "'flow.step_times': missing"},
      {"keys", "fluid dt and steps_per_update both", "run --set 'fluid.dt=\"1e-5 s\"' --out {D}/o", 2, "not both"},
      {"keys", "unknown run kind", "run --set 'simulation.kind=\"magic\"' --out {D}/o", 2, "must be one of \"dem\", \"seepage\", \"suffusion\""},
      {"keys", "zero threads", "run --set simulation.threads=0 --out {D}/o", 2, "value 0 is outside the allowed range [1, 256]"},
      {"keys", "negative confining stress", "run --set confinement.stress=-5 --out {D}/o", 2, "'confinement.stress': value -5 is outside"},
      {"keys", "triaxial: zero confining stress", "triaxial " + tx + " --set confinement.stress=0 --out {D}/t", 2, "'confinement.stress': value 0 is outside the allowed range [1, 100000000] Pa"},
      {"keys", "triaxial: negative confining stress", "triaxial " + tx + " --set confinement.stress=-5e4 --out {D}/t", 2, "'confinement.stress': value -50000 is outside"},
      {"keys", "triaxial: strain rate far from quasi-static", "triaxial " + tx + " --set triaxial.strain_rate=500 --out {D}/t", 2, "'triaxial.strain_rate': strain rate 500 1/s gives an inertial number 0.231 at sigma_3 = 50 kPa"},
      {"keys", "triaxial: K0 consolidation", "triaxial " + tx + " --set 'confinement.mode=\"k0\"' --out {D}/t", 2, "key 'confinement.mode': a triaxial test consolidates isotropically"},
      {"keys", "triaxial: without [confinement]", "triaxial {D}/tx_noconf.toml --out {D}/t", 2, "a triaxial test needs [confinement] with stress = sigma_3"},
      {"keys", "triaxial: an outlet plate", "triaxial " + tx + " --set 'plate.hole=\"1 mm\"' --set 'plate.pitch=\"2 mm\"' --out {D}/t", 2, "[plate]: a triaxial test stands on a solid base platen"},
      {"keys", "triaxial: a suffusion scenario", "triaxial " + std::string(DFMDEM_SOURCE_DIR) + "/scenarios/s2-box-fc05.toml --out {D}/t", 2, "key 'simulation.kind' is \"suffusion\"; `dfmdem triaxial` runs kind = \"triaxial\""},
      {"flags", "triaxial: neither a scenario nor --fit", "triaxial --out {D}/t", 2, "give a scenario file or --fit DIR..., not neither"},
      {"files", "triaxial --fit on a directory without a test", "triaxial --fit {D}/adir {D}/adir --out {D}/f", 2, "adir: no summary.json (not a finished `dfmdem triaxial` run)"},
      {"keys", "negative duration", "run --set 'run.duration=\"-1 s\"' --out {D}/o", 2, "'run.duration': value -1 is outside"},
      {"keys", "zero density", "run --set 'materials[0].density=0' --out {D}/o", 2, "'materials[0].density': value 0 is outside"},
      {"keys", "Poisson's ratio beyond the lattice relations", "run --set 'materials[0].young=\"1 GPa\"' --set 'materials[0].poisson=0.3' --out {D}/o", 2, "'materials[0].poisson': value 0.3 is outside"},
      {"keys", "unknown material name", "run --set 'grading.class[0].material=\"steel\"' --out {D}/o", 2, "unknown material 'steel' (defined: coarse, fine)"},
      {"keys", "plate pitch below the hole", "run --set 'plate.pitch=\"0.5 mm\"' --out {D}/o", 2, "must be larger than the hole"},
      {"keys", "memory budget", "run --set run.max_memory_gb=0.001 --out {D}/o", 2, "GB of memory"},
      // Disk
      {"disk", "run directory cannot be created", "run --out /proc/dfmdem-no-such-dir --set 'run.duration=\"0.1 ms\"'", 1, "cannot create directory /proc/dfmdem-no-such-dir"},
      {"disk", "run directory holds other files", "run --out {D}/full", 2, "is not empty (notes.txt)"},
      {"disk", "--overwrite on a directory that is no run's", "run --out {D}/full --overwrite", 2, "is no dfmdem run directory"},
      {"disk", "specimen into a run directory", "specimen " + std::string(DFMDEM_SOURCE_DIR) + "/scenarios/s2-box-fc05.toml --out {D}/full", 2,
       "holds other files (notes.txt): a specimen directory holds specimen.txt and summary.json only"},
      {"disk", "study directory of another study", "study " + smoke + " --out {D}/other_study", 2, "holds another study"},
      // Signals and concurrency (a run held busy in the background)
      {"signals", "SIGTERM while the specimen is built",
       "sh:(DFMDEM run --out {D}/sig1 & p=$!; sleep 1.5; kill -TERM $p; wait $p; echo exit=$?)", 143,
       "stopped by SIGTERM while building the specimen"},
      {"signals", "SIGTERM while the specimen is consolidated",
       "sh:(DFMDEM run --out {D}/sig3 --set 'confinement.stress=\"100 kPa\"' > {D}/sig3.log 2>&1 & p=$!; "
       "for i in $(seq 600); do grep -q 'consolidating to' {D}/sig3.log && break; sleep 0.1; done; "
       "s=$(date +%s); kill -TERM $p; wait $p; e=$?; [ $(( $(date +%s) - s )) -le 3 ] && echo 'stopped within 3 s'; "
       "echo exit=$e; cat {D}/sig3.log)", 143,
       "stopped within 3 s"},  // the consolidation alone takes several seconds more
      {"signals", "SIGINT during the run",
       "sh:(DFMDEM run --out {D}/sig2 --set 'run.duration=\"40 ms\"' & p=$!; sleep 12; kill -INT $p; wait $p; echo exit=$?)", 130,
       "stopped by SIGINT"},  // at a step, or while the specimen is built on a slow machine
      {"concurrency", "second run on a directory in use",
       "sh:(DFMDEM run --out {D}/busy --set 'run.duration=\"0.5 ms\"' > /dev/null 2>&1 & sleep 1.5; DFMDEM run --out {D}/busy --overwrite; echo exit=$?; wait)", 2,
       "is in use by another run (process"},
  };
  ASSERT_GE(faults.size(), 40u);
  std::string table = "| group | case | command | exit | message (last line) |\n|---|---|---|---|---|\n";
  for (const Fault& f : faults) {
    std::string cmd;
    if (f.args.rfind("sh:", 0) == 0) {
      cmd = expand(f.args.substr(3), dir.string());
      for (std::size_t at; (at = cmd.find("DFMDEM")) != std::string::npos;) cmd.replace(at, 6, DFMDEM_CLI);
    } else {
      cmd = "timeout 60 " + std::string(DFMDEM_CLI) + " " + expand(f.args, dir.string());
    }
    const Result r = run(cmd);
    int code = r.code;
    if (const auto at = r.output.rfind("exit="); f.args.rfind("sh:", 0) == 0 && at != std::string::npos)
      code = std::atoi(r.output.c_str() + at + 5);
    EXPECT_EQ(code, f.code) << f.name << ": " << cmd << "\n" << r.output;
    const std::string says = expand(f.says, dir.string());
    EXPECT_NE(r.output.find(says), std::string::npos) << f.name << ": expected '" << says << "' in\n" << r.output;
    std::string shown = last_line(r.output);
    if (shown.rfind("exit=", 0) == 0) {  // the shell's line: the message is the one before
      const std::string rest = r.output.substr(0, r.output.rfind("exit="));
      shown = last_line(rest);
    }
    auto cell = [&](std::string s) {
      for (std::size_t at; (at = s.find(dir.string())) != std::string::npos;) s.replace(at, dir.string().size(), "DIR");
      for (std::size_t at; (at = s.find(DFMDEM_SOURCE_DIR)) != std::string::npos;) s.replace(at, std::string(DFMDEM_SOURCE_DIR).size(), ".");
      for (std::size_t at; (at = s.find("{D}")) != std::string::npos;) s.replace(at, 3, "DIR");
      for (std::size_t at; (at = s.find("DFMDEM")) != std::string::npos;) s.replace(at, 6, "dfmdem");
      for (std::size_t at = 0; (at = s.find('|', at)) != std::string::npos; at += 2) s.replace(at, 1, "\\|");
      return s;
    };
    table += "| " + f.group + " | " + f.name + " | `" + cell(f.args.rfind("sh:", 0) == 0 ? f.args.substr(3) : "dfmdem " + f.args) +
             "` | " + std::to_string(f.code) + " | " + cell(shown) + " |\n";
  }
  // The refused runs, study and specimen left the foreign directory as it was: not even a lock file.
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir / "full")) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"notes.txt"});
  if (const char* out = std::getenv("DFMDEM_TABLE_OUT")) std::ofstream(out) << table;
}

}  // namespace
