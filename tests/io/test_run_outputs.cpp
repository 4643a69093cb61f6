// The run directory component (sim/run_outputs.hpp) and the archives
// (io/archive.hpp): one visitor writes and reads the same bytes; a restart
// cuts the series back to the checkpoint's sizes, restores the .pvd series
// and the snapshot numbering, and refuses a series the checkpoint never had.
#include <gtest/gtest.h>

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
  RunOutputs out(dir.string(), {"particles"}, true);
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
