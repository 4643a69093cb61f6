#pragma once
// Bridges the DEM engine to the plain-array analysis functions.
#include <vector>

#include "analysis/contact_stats.hpp"
#include "core/container.hpp"
#include "dem/engine.hpp"
#include "io/csv_writer.hpp"

namespace dfmdem {

// Every touching contact of the engine as a ContactSample.
std::vector<ContactSample> collect_contacts(const DemEngine& e);
ContactStats engine_contact_stats(DemEngine& e);

// layers.csv (SPEC §15), the same in every run kind: its columns, and the
// rows of the moment t [s] (one per layer of the box's height; layer 1 at
// the top when top_down).
const std::vector<std::string>& layer_columns();
void layer_rows(CsvWriter& out, double t, const ParticleStore& P, const ContainerGeometry& box, int layers,
                bool top_down);

// Prints "label: t = ... s / ... s (..%), ... steps/s, ETA ..." to stderr at
// most every `every_s` wall seconds (and always when forced).
class Progress {
 public:
  Progress(std::string label, double total_time, double every_s = 2.0);
  void update(double sim_time, std::uint64_t steps, const std::string& extra = "",
              bool force = false);
  double elapsed() const;

 private:
  std::string label_;
  double total_, every_;
  double start_, last_ = -1e300;
  std::uint64_t steps0_ = 0;
  bool started_ = false;
};

}  // namespace dfmdem
