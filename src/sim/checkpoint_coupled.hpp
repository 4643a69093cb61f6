#pragma once
// CoupledModel state in a checkpoint (io/checkpoint.hpp): the step counters,
// the last fluid step's statistics and boundary pressures, and the per-id
// fluid terms the DEM steps between fluid steps apply (CoupledModel::State).
#include "coupling/coupled.hpp"
#include "io/checkpoint.hpp"

namespace dfmdem {

// Writes section "coupled"; changes nothing in `model`.
void save_coupled(BinaryWriter& out, const CoupledModel& model);
// Reads section "coupled" into `model` (its engine and fluid loaded first:
// sim/checkpoint_dem.hpp, sim/checkpoint_fluid.hpp).
void load_coupled(BinaryReader& in, CoupledModel& model);

}  // namespace dfmdem
