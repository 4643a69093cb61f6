#include "sim/run_outputs.hpp"
#include "core/hash.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "core/atomic_file.hpp"
#include "dfmdem/version.hpp"
#include "io/archive.hpp"
#include "sim/provenance.hpp"
#include "sim/summary_units.hpp"
#include "scenario/scenario_reader.hpp"

#ifndef DFMDEM_PYTHON_EXE
#define DFMDEM_PYTHON_EXE "/usr/bin/python3"
#endif

namespace dfmdem {

namespace {

// What a checkpoint keeps of the outputs (section "run.outputs").
struct OutputsRecord {
  std::string run_id;  // of the run directory (RunDirectory)
  std::vector<std::pair<std::string, std::uint64_t>> series;    // file, size [bytes]
  std::uint64_t snapshots = 0;
  std::vector<std::vector<std::pair<double, std::string>>> pvd;  // entries of each .pvd series
};

template <class Ar, class S>
  requires state_of<S, OutputsRecord>
void fields(Ar& ar, S& r) {
  ar.str(r.run_id);
  ar.items(r.series, [&ar](auto& f) {
    ar.str(f.first);
    ar.pod(f.second);
  });
  ar.pod(r.snapshots);
  ar.items(r.pvd, [&ar](auto& entries) {
    ar.items(entries, [&ar](auto& e) {
      ar.pod(e.first);
      ar.str(e.second);
    });
  });
}

}  // namespace

Restart open_restart(const std::string& checkpoint) {
  Restart r;
  r.reader = std::make_unique<BinaryReader>(checkpoint);
  r.reader->begin_section("run.scenario");
  r.scenario.text = r.reader->str();
  r.scenario.source = r.reader->str();
  r.reader->end_section();
  return r;
}

RunOutputs::RunOutputs(std::string dir, std::vector<std::string> pvd, bool checkpoints, RunDirectory::Mode mode)
    : run_dir_(dir, mode), dir_(std::move(dir)), pvd_names_(std::move(pvd)) {
  if (console_log()) log_ = std::make_unique<ConsoleLog>(dir_ + "/run.log");
  if (!pvd_names_.empty()) make_directories(dir_ + "/vtk");
  make_directories(dir_ + "/plots");
  if (checkpoints) make_directories(dir_ + "/checkpoints");
  for (const auto& name : pvd_names_) pvd_.push_back(std::make_unique<PvdSeries>(dir_ + "/vtk/" + name + ".pvd"));
}

RunOutputs::~RunOutputs() = default;

CsvWriter& RunOutputs::series(const std::string& file, const std::vector<std::string>& columns) {
  const bool append = resuming_;
  if (append && std::find(resumed_.begin(), resumed_.end(), file) == resumed_.end())
    throw std::runtime_error(fmt::format("{}/{}: not among the series of the checkpoint restarted from", dir_, file));
  series_.emplace_back(file, std::make_unique<CsvWriter>(dir_ + "/" + file, columns, append));
  return *series_.back().second;
}

void RunOutputs::snapshot(double t, std::initializer_list<std::function<void(const std::string&)>> write) {
  if (write.size() != pvd_.size())
    throw std::logic_error(fmt::format("RunOutputs::snapshot: {} writers for {} series", write.size(), pvd_.size()));
  std::size_t k = 0;
  for (const auto& w : write) {
    const std::string file = fmt::format("{}_{:05d}.vtu", pvd_names_[k], snapshots_);
    w(dir_ + "/vtk/" + file);
    pvd_[k]->add(t, file);
    ++k;
  }
  ++snapshots_;
}

void RunOutputs::checkpoint(std::uint64_t step, std::size_t keep, const RunScenario& scenario,
                            const std::function<void(BinaryWriter&)>& state) {
  BinaryWriter w(checkpoint_path(dir_, step));
  w.begin_section("run.scenario");
  w.str(scenario.text);
  w.str(scenario.source);
  w.end_section();
  state(w);
  OutputsRecord rec;
  rec.run_id = run_id();
  for (const auto& [file, writer] : series_)
    rec.series.emplace_back(file, std::filesystem::file_size(dir_ + "/" + file));
  rec.snapshots = snapshots_;
  for (const auto& p : pvd_) rec.pvd.push_back(p->entries());
  SaveArchive ar(w);
  ar.begin("run.outputs");
  fields(ar, rec);
  ar.end();
  w.commit();
  // Keep the newest `keep` files.
  std::vector<std::string> all;
  for (const auto& entry : std::filesystem::directory_iterator(dir_ + "/checkpoints"))
    if (entry.path().extension() == ".ckpt") all.push_back(entry.path().string());
  std::sort(all.begin(), all.end());  // zero-padded step numbers
  for (std::size_t k = 0; k + keep < all.size(); ++k) std::filesystem::remove(all[k]);
}

void RunOutputs::resume(BinaryReader& in) {
  LoadArchive ar(in);
  OutputsRecord rec;
  ar.begin("run.outputs");
  fields(ar, rec);
  ar.end();
  // Everything checked before the first file is cut; a mismatch is bad
  // input (exit 2): the wrong checkpoint or the wrong directory.
  const auto refuse = [&](const std::string& what) {
    throw ScenarioError(fmt::format("checkpoint {}: {}", in.path(), what));
  };
  if (rec.run_id != run_id())
    refuse(fmt::format("the checkpoint belongs to run {}, the run directory {} holds run {}: restart in the run "
                        "directory the checkpoint belongs to (or without --out)",
                        rec.run_id, dir_, run_id()));
  for (const auto& [file, size] : rec.series) {
    const std::string path = dir_ + "/" + file;
    if (!std::filesystem::exists(path) || std::filesystem::file_size(path) < size)
      refuse(fmt::format("{} is missing or shorter than when the checkpoint was written ({} bytes): restart in the "
                          "run directory the checkpoint belongs to",
                          path, size));
  }
  if (rec.pvd.size() != pvd_.size())
    refuse(fmt::format("the checkpoint has {} snapshot series, this run {}", rec.pvd.size(), pvd_.size()));
  for (const auto& [file, size] : rec.series) {
    std::filesystem::resize_file(dir_ + "/" + file, size);
    resumed_.push_back(file);
  }
  for (std::size_t k = 0; k < pvd_.size(); ++k) pvd_[k]->restore(std::move(rec.pvd[k]));
  snapshots_ = rec.snapshots;
  resuming_ = true;
}

void RunOutputs::write_text(const std::string& file, const std::string& text) const {
  write_atomically(dir_ + "/" + file, [&](std::ostream& o) { o << text; });
}

void RunOutputs::write_summary(const JsonObject& summary) const {
  // Provenance (sim/provenance.hpp) after the run's own keys.
  JsonObject s = summary;
  s.emplace_back("run_id", run_id());
  s.emplace_back("started_utc", run_dir_.started_utc());
  s.emplace_back("written_utc", utc_now());
  s.emplace_back("host", host_name());
  s.emplace_back("command_line", command_line());
  s.emplace_back("git_commit", std::string(git_commit()));
  // The scenario as run (DIR/scenario.toml, overrides applied): its FNV-1a 64 hash, to tell runs of one scenario.
  if (const std::string p = dir_ + "/scenario.toml"; std::filesystem::exists(p)) {
    std::ifstream in(p, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    s.emplace_back("scenario_fnv1a64", fmt::format("{:016x}", fnv1a64(text)));
  }
  write_json_atomically(dir_ + "/summary.json", with_units(std::move(s)));
}

bool RunOutputs::plot(const std::string& script) const { return make_plots(script, dir_); }

bool make_plots(const std::string& plot_script, const std::string& run_dir, const std::vector<std::string>& args) {
  if (plot_script.empty() || !std::filesystem::exists(plot_script)) {
    fmt::print(stderr, "warning: plot script {} not found; no plots written\n", plot_script);
    return false;
  }
  // Single quotes around each word: a quote inside one is closed, escaped and reopened.
  const auto quoted = [](const std::string& w) {
    std::string q = "'";
    for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  std::string cmd = fmt::format("{} {} {}", DFMDEM_PYTHON_EXE, quoted(plot_script), quoted(run_dir));
  for (const std::string& a : args) cmd += " " + quoted(a);
  std::fflush(stdout);  // our lines first, then the script's
  if (std::system(cmd.c_str()) != 0) {
    fmt::print(stderr, "warning: `{}` failed; no plots written (needs python3-matplotlib)\n", cmd);
    return false;
  }
  return true;
}

}  // namespace dfmdem
