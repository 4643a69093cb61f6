#pragma once
// A run directory held by one run (issue 18, "nothing lost, nothing mixed").
//
//   RunDirectory d(dir, RunDirectory::Mode::Fresh);  // refused if dir holds anything
//   d.run_id();                                      // written to .dfmdem-run, checkpoints, summary.json
//
// - Fresh: the directory is created or must be empty; a run never writes
//   over another run's files.
// - Overwrite (`--overwrite`): a directory that a dfmdem run made (it has
//   .dfmdem-run, or summary.json, timeseries.csv or scenario.toml) or an
//   empty one is cleared first; any other non-empty directory is refused, so
//   that a mistyped --out cannot wipe a folder.
// - Continue (`--restart`): the directory must hold a run; its run id is the
//   one the checkpoint must carry (RunOutputs::resume checks it).
//
// Every mode takes an exclusive lock, run.lock (flock: released by the
// kernel when the process ends, however it ends), for the object's life; a
// second run on the same directory is refused naming the holder's pid.
// Refusals are ScenarioError (bad input, exit 2) naming the directory and the
// ways on.
#include <string>

namespace dfmdem {

class RunDirectory {
 public:
  enum class Mode { Fresh, Overwrite, Continue };
  RunDirectory(std::string dir, Mode mode);
  ~RunDirectory();
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;

  const std::string& dir() const { return dir_; }
  // 16 hex digits, new for a fresh or overwritten directory, read back when continuing.
  const std::string& run_id() const { return run_id_; }
  // When the run began (UTC, ISO 8601): kept in .dfmdem-run, so a restart reports the first start.
  const std::string& started_utc() const { return started_; }

  static constexpr const char* kMarker = ".dfmdem-run";
  static constexpr const char* kLock = "run.lock";

 private:
  std::string dir_, run_id_, started_;
  int lock_fd_ = -1;
};

}  // namespace dfmdem
