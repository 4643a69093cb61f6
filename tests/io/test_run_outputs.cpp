// The run directory component (sim/run_outputs.hpp) and the archives
// (io/archive.hpp): one visitor writes and reads the same bytes; a restart
// cuts the series back to the checkpoint's sizes, restores the .pvd series
// and the snapshot numbering, and refuses a series the checkpoint never had.
#include <gtest/gtest.h>
#include <unistd.h>

#include <functional>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <utility>

#include "io/archive.hpp"
#include "io/checkpoint.hpp"
#include "sim/monitor_table.hpp"
#include "sim/run_outputs.hpp"

namespace dfmdem {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("dfmdem_outputs_" + name);
  fs::remove_all(d);
  return d;
}

struct Probe {
  double a = 0;
  bool flag = false;
  std::size_t n = 0;
  std::vector<int> v;
  std::vector<std::string> names;
};

template <class Ar, class S>
  requires state_of<S, Probe>
void fields(Ar& ar, S& p) {
  ar.pod(p.a);
  ar.flag(p.flag);
  ar.u64(p.n);
  ar.vec(p.v);
  ar.items(p.names, [&ar](auto& s) { ar.str(s); });
}

TEST(Archive, OneVisitorWritesAndReadsTheSameFields) {
  const std::string path = ::testing::TempDir() + "dfmdem_archive.ckpt";
  const Probe p{2.5, true, 7, {1, 2, 3}, {"x", "", "yz"}};
  {
    BinaryWriter w(path);
    SaveArchive ar(w);
    ar.begin("probe");
    fields(ar, std::as_const(p));
    ar.end();
    w.commit();
  }
  BinaryReader r(path);
  LoadArchive ar(r);
  Probe q;
  q.names = {"stale"};
  ar.begin("probe");
  fields(ar, q);
  ar.end();  // throws unless every byte was read
  EXPECT_EQ(q.a, p.a);
  EXPECT_EQ(q.flag, p.flag);
  EXPECT_EQ(q.n, p.n);
  EXPECT_EQ(q.v, p.v);
  EXPECT_EQ(q.names, p.names);
}

TEST(RunOutputs, RestartCutsTheSeriesBackAndContinuesTheSnapshots) {
  const fs::path dir = fresh_dir("restart");
  std::string ckpt;
  {
    RunOutputs out(dir.string(), {"particles"}, true);
    CsvWriter& ts = out.series("timeseries.csv", {"time_s", "x"});
    ts.row({0.0, 1.0});
    out.snapshot(0.0, {[](const std::string& p) { std::ofstream(p) << "a"; }});
    out.checkpoint(10, 2, {"[simulation]\nkind = \"dem\"\n", "mine.toml"}, [](BinaryWriter& w) {
      w.begin_section("run.mine");
      w.pod(42);
      w.end_section();
    });
    ckpt = checkpoint_path(dir.string(), 10);
    ts.row({1.0, 2.0});  // after the checkpoint: cut on restart
    out.snapshot(1.0, {[](const std::string& p) { std::ofstream(p) << "b"; }});
  }
  EXPECT_NE(slurp(dir / "timeseries.csv").find("1,2"), std::string::npos);
  Restart restart = open_restart(ckpt);
  EXPECT_EQ(restart.scenario.text, "[simulation]\nkind = \"dem\"\n");
  EXPECT_EQ(restart.scenario.source, "mine.toml");
  BinaryReader& r = *restart.reader;
  r.begin_section("run.mine");
  EXPECT_EQ(r.get<int>(), 42);
  r.end_section();
  RunOutputs out(dir.string(), {"particles"}, true, RunDirectory::Mode::Continue);
  out.resume(r);
  EXPECT_EQ(slurp(dir / "timeseries.csv"), "time_s,x\n0,1\n");
  EXPECT_EQ(out.snapshots(), 1u);
  EXPECT_EQ(slurp(dir / "vtk/particles.pvd").find("particles_00001.vtu"), std::string::npos);
  CsvWriter& ts = out.series("timeseries.csv", {"time_s", "x"});
  ts.row({1.0, 3.0});
  EXPECT_EQ(slurp(dir / "timeseries.csv"), "time_s,x\n0,1\n1,3\n");
  out.snapshot(1.0, {[](const std::string& p) { std::ofstream(p) << "c"; }});
  EXPECT_EQ(slurp(dir / "vtk/particles_00001.vtu"), "c");
  EXPECT_THROW(out.series("other.csv", {"t"}), std::runtime_error);
}

// Issue 18: a new run refuses a non-empty directory; --overwrite clears a
// run's directory but no other; one run at a time; a restart refuses a
// checkpoint of another run and a shorter series without cutting anything.
TEST(RunOutputs, DirectoriesAreNeverShared) {
  const fs::path dir = fresh_dir("shared");
  auto error_of = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string ckpt;
  std::string first_id;
  {
    RunOutputs out(dir.string(), {}, true);
    first_id = out.run_id();
    EXPECT_EQ(first_id.size(), 16u);
    out.series("timeseries.csv", {"t"}).row({0.0});
    out.checkpoint(5, 2, {"[simulation]\n", "a.toml"}, [](BinaryWriter&) {});
    ckpt = checkpoint_path(dir.string(), 5);
    // A second run on the same directory while this one holds it.
    const std::string busy = error_of([&] { RunOutputs(dir.string(), {}, true, RunDirectory::Mode::Overwrite); });
    EXPECT_NE(busy.find("in use by another run (process " + std::to_string(::getpid())), std::string::npos) << busy;
  }
  const std::string full = error_of([&] { RunOutputs(dir.string(), {}, true); });
  EXPECT_NE(full.find("is not empty"), std::string::npos) << full;
  EXPECT_NE(full.find("--overwrite"), std::string::npos) << full;
  EXPECT_NE(full.find("--restart"), std::string::npos) << full;
  // A checkpoint of another run: refused before any file is cut.
  const fs::path other = fresh_dir("shared_other");
  { RunOutputs o(other.string(), {}, true); o.series("timeseries.csv", {"t"}).row({1.0}); o.series("timeseries.csv", {"t"}); }
  const std::string before = slurp(other / "timeseries.csv");
  {
    Restart r = open_restart(ckpt);
    RunOutputs o(other.string(), {}, true, RunDirectory::Mode::Continue);
    const std::string foreign = error_of([&] { o.resume(*r.reader); });
    EXPECT_NE(foreign.find("belongs to run " + first_id), std::string::npos) << foreign;
  }
  EXPECT_EQ(slurp(other / "timeseries.csv"), before);
  // --overwrite clears the run's directory and gives it a new run id.
  {
    RunOutputs out(dir.string(), {}, true, RunDirectory::Mode::Overwrite);
    EXPECT_NE(out.run_id(), first_id);
    EXPECT_FALSE(fs::exists(dir / "timeseries.csv"));
    EXPECT_FALSE(fs::exists(ckpt));
  }
  // ... but not a directory no run made.
  const fs::path mine = fresh_dir("shared_mine");
  fs::create_directories(mine);
  std::ofstream(mine / "thesis.tex") << "x";
  const std::string foreign_dir = error_of([&] { RunOutputs(mine.string(), {}, true, RunDirectory::Mode::Overwrite); });
  EXPECT_NE(foreign_dir.find("no dfmdem run directory"), std::string::npos) << foreign_dir;
  EXPECT_TRUE(fs::exists(mine / "thesis.tex"));
  // A restart needs a run to continue.
  const std::string none = error_of([&] { RunOutputs(fresh_dir("shared_none").string(), {}, true, RunDirectory::Mode::Continue); });
  EXPECT_NE(none.find("holds no dfmdem run to continue"), std::string::npos) << none;
}

TEST(RunOutputs, KeepsTheNewestCheckpoints) {
  const fs::path dir = fresh_dir("keep");
  RunOutputs out(dir.string(), {}, true);
  for (std::uint64_t s : {1, 2, 3}) out.checkpoint(s, 2, {}, [](BinaryWriter&) {});
  EXPECT_FALSE(fs::exists(checkpoint_path(dir.string(), 1)));
  EXPECT_TRUE(fs::exists(checkpoint_path(dir.string(), 2)));
  EXPECT_EQ(latest_checkpoint(dir.string()), checkpoint_path(dir.string(), 3));
}

struct Sample {
  ContactStats contacts;
  double t;
};

TEST(MonitorTable, ColumnsAndRowsComeFromOneTable) {
  const MonitorTable<Sample> table =
      concat<Sample>({{{"time_s", [](const Sample& s) { return s.t; }}}, contact_monitors<Sample>()});
  const auto names = columns(table);
  ASSERT_EQ(names.size(), 12u);
  EXPECT_EQ(names[0], "time_s");
  EXPECT_EQ(names[1], "contacts");
  EXPECT_EQ(names.back(), "coordination");
  Sample s{};
  s.t = 0.5;
  s.contacts.contacts = 9;
  s.contacts.coordination = 3.25;
  const auto values = row(table, s);
  EXPECT_EQ(values[0], 0.5);
  EXPECT_EQ(values[1], 9.0);
  EXPECT_EQ(values.back(), 3.25);
}

}  // namespace
}  // namespace dfmdem
