#pragma once
// DfmFluid state in a checkpoint (io/checkpoint.hpp): the inputs that rebuild
// the same mesh, and the pressure and pore volumes on it (fluid::DfmState).
#include "fluid/dfm.hpp"
#include "io/checkpoint.hpp"

namespace dfmdem {

// Writes section "fluid". For a bitwise restart call fluid.reset_solver() at
// the checkpoint moment in the running model too (the restored one starts
// with a fresh solver).
void save_fluid(BinaryWriter& out, const fluid::DfmFluid& fluid);

// Reads section "fluid" and restores it into `fluid`, constructed with the
// saver's DfmSetup (the container is checked). Replays the last rebuild
// (+ move): costs one triangulation. Throws std::runtime_error naming the
// file on a container mismatch or when the replayed mesh differs.
void load_fluid(BinaryReader& in, fluid::DfmFluid& fluid);

}  // namespace dfmdem
