#pragma once
// The monitors of a suffusion run (docs/theory/monitors.md): timeseries.csv's table over a
// sample of the coupled model, and the per-region rows (regions.csv;
// layers.csv is every run kind's: sim/monitors.hpp). The contact columns
// are those of every run kind (sim/monitor_table.hpp); the flow, erosion
// and mesh columns are this run's.
#include <cstdint>
#include <limits>
#include <vector>

#include "analysis/contact_stats.hpp"
#include "coupling/coupled.hpp"
#include "dem/servo.hpp"
#include "io/archive.hpp"
#include "io/csv_writer.hpp"
#include "scenario/suffusion_scenario.hpp"
#include "sim/erosion.hpp"
#include "sim/monitor_table.hpp"

namespace dfmdem {

// The specimen at the start of the run (checkpointed with it).
struct SpecimenOrigin {
  std::vector<Vec3> x0_by_id;  // initial positions by stable id [m]
  double mass_total = 0, mass_fines = 0;  // [kg]
  std::uint64_t count_coarse = 0, count_fine = 0;
  double height = 0;  // top of the coarse skeleton [m]
  double specimen_porosity = std::numeric_limits<double>::quiet_NaN();  // of the generated specimen (its report)
  // Everything above of the particles P (specimen_porosity untouched).
  void record(const ParticleStore& P);
};

// What the monitors carry from one row to the next (checkpointed).
struct MonitorMemory {
  double porosity_initial = std::numeric_limits<double>::quiet_NaN();  // the first row's mean cell porosity
  double strain_energy = std::numeric_limits<double>::quiet_NaN();     // the last row's [J], and its time [s]
  double strain_time = 0;
  double wall_volume_initial = std::numeric_limits<double>::quiet_NaN();  // the first row's enclosed volume [m^3]
  // The walls' stresses summed over the steps since the last row [Pa] and
  // their count: the rows' means (a wall's stress rattles from step to step
  // as fines hit it and the platen's contacts open and close).
  double wall_axial_sum = 0, wall_lateral_sum = 0;
  std::uint64_t wall_samples = 0;
  // Under servo walls: the largest |mean / target - 1| of a row after the first [-].
  double wall_axial_worst = 0, wall_lateral_worst = 0;
  bool warned_darcy = false;  // the Darcy-law warning is printed once per process (not checkpointed)
};

template <class Ar, class S>
  requires state_of<S, SpecimenOrigin>
void fields(Ar& ar, S& o) {
  ar.vec(o.x0_by_id);
  ar.pod(o.mass_total);
  ar.pod(o.mass_fines);
  ar.pod(o.count_coarse);
  ar.pod(o.count_fine);
  ar.pod(o.height);
  ar.pod(o.specimen_porosity);
}

template <class Ar, class S>
  requires state_of<S, MonitorMemory>
void fields(Ar& ar, S& m) {
  ar.pod(m.porosity_initial);
  ar.pod(m.strain_energy);
  ar.pod(m.strain_time);
  ar.pod(m.wall_volume_initial);
  ar.pod(m.wall_axial_sum);
  ar.pod(m.wall_lateral_sum);
  ar.pod(m.wall_samples);
  ar.pod(m.wall_axial_worst);
  ar.pod(m.wall_lateral_worst);
}

// One row's worth of the coupled model: the inputs, then the aggregates
// measure() computes from them (each loop over particles or cells once).
struct SuffusionSample {
  SuffusionSample(DemEngine& e_, const CoupledModel& model_, const SuffusionScenario& spec_, const Erosion& erosion_,
                  const SpecimenOrigin& origin_, double gradient_)
      : e(e_), model(model_), spec(spec_), erosion(erosion_), origin(origin_), gradient(gradient_) {}
  DemEngine& e;
  const CoupledModel& model;
  const SuffusionScenario& spec;
  const Erosion& erosion;
  const SpecimenOrigin& origin;
  double gradient = 0;  // [-]
  double length = 0;    // the length the gradient is over (SuffusionRun::flow_length) [m]
  double wall_s = 0;    // wall time of the run [s]

  ContactStats contacts;
  double dp = 0, area = 0, q = 0, darcy = 0;           // [Pa], [m^2], [m^3/s], [m/s]
  double m_fines = 0, disp = 0, height = 0;            // remaining fines [kg], their summed displacement [m], skeleton top [m]
  std::size_t n_fines = 0, cells = 0;
  double phi_mean = 0, vp_sum = 0, v_sum = 0, speed = 0;  // mean porosity, pore and cell volume [m^3], vp-weighted speed
  double re_p_mean = 0, re_p_max = 0;                   // pore Reynolds number
  double dir = 1;                                       // +1: flow upward, -1: downward
  double strain_rate = 0, m_e_fines = 0;                // [W], [-]
  ServoReading walls;                                   // wall stresses and enclosed volume (set by the run)
  double wall_axial_mean = 0, wall_lateral_mean = 0;    // over the steps since the last row [Pa] (set by the run)
  double wall_volume0 = 0;                              // the first row's enclosed volume [m^3]
};

// Fills the aggregates of s and moves `memory` on to this row.
void measure(SuffusionSample& s, MonitorMemory& memory);

// timeseries.csv's columns of a suffusion run.
const MonitorTable<SuffusionSample>& suffusion_monitors();

// regions.csv's columns and the rows of one sample (one per [[run.regions]] box).
const std::vector<std::string>& region_columns();
void region_rows(CsvWriter& out, const SuffusionSample& s);

}  // namespace dfmdem
