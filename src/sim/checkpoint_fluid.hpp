#pragma once
// DfmFluid state in a checkpoint (io/checkpoint.hpp): the inputs that rebuild
// the same mesh, the pressure and pore volumes on it, and the pressure
// solver's pattern and factorized values (fluid::DfmState).
#include "fluid/dfm.hpp"
#include "io/checkpoint.hpp"

namespace dfmdem {

// Writes section "fluid" (fluid format 2). Changes nothing in `fluid`: the
// restored model continues bitwise like the running one (same thread count),
// whenever the checkpoint is taken.
void save_fluid(BinaryWriter& out, const fluid::DfmFluid& fluid);

// Reads section "fluid" and restores it into `fluid`, constructed with the
// saver's DfmSetup (the container is checked). Replays the last rebuild
// (+ move) and the solver's analysis + factorization: costs one
// triangulation and one factorization. Throws std::runtime_error naming the
// file on a container mismatch, a file of fluid format 1 (written before the
// solver state was kept), or when the replayed mesh or solver state differs.
// container_follows: the run's fluid container follows its walls
// (CoupledModel::follow_container), so the checkpoint's container, of the
// same shape, is taken instead of checked.
void load_fluid(BinaryReader& in, fluid::DfmFluid& fluid, bool container_follows = false);

}  // namespace dfmdem
