#pragma once
// DEM engine state in a checkpoint (io/checkpoint.hpp): particles (every
// array, ids, the id map and next id), settings, wall state, counters and
// the neighbour lists exactly as they are (DemEngine::restart_state(): pair
// and wall lists with their tangential-spring history, the last build's ids,
// radii and walls, the displacement bound, the pending-rebuild flag).
//
// Contract for a bitwise restart (same thread count): the running engine is
// saved at any moment, with no call of its own (its trajectory is untouched);
// the restarted engine is built with the same materials, walls and
// contact-table edits, prepare()d (particles may be those of the scenario's
// start), loaded, and both then step identically, list rebuilds at the same
// steps included. See CheckpointDem.*.
#include "dem/engine.hpp"
#include "io/checkpoint.hpp"

namespace dfmdem {

// Writes section "dem" (sub-sections dem.format, dem.settings, dem.particles,
// dem.walls, dem.lists).
void save_engine(BinaryWriter& out, const DemEngine& e);

// Reads section "dem" into e: replaces the particles, restores the settings
// (all but `threads`, which stays the caller's: the per-thread row partition
// is recomputed for it; a different thread count continues correctly but not
// bitwise), the wall state (positions, velocities, forces), time, steps, list
// builds and the neighbour lists. e's walls must match the checkpoint's in
// number, names and kinds, its contact table in every entry; otherwise throws
// std::runtime_error naming the file and the difference. A "dem" section of
// another format (1: the history-only layout before the exact lists) is
// refused with its format named. Prepares e if it was not.
void load_engine(BinaryReader& in, DemEngine& e);

}  // namespace dfmdem
