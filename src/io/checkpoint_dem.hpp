#pragma once
// DEM engine state in a checkpoint (io/checkpoint.hpp): particles (every
// array, ids, the id map and next id), settings, counters, contact history,
// wall state.
//
// Contract for a bitwise restart (same thread count): at the checkpoint
// moment the running engine calls invalidate_neighbors() and is saved; the
// restarted engine is built with the same materials, walls and contact-table
// edits, prepare()d (particles may be those of the scenario's start), loaded,
// and both then step identically. See Checkpoint.DemRestartIsBitwise.
#include "dem/engine.hpp"
#include "io/checkpoint.hpp"

namespace dfmdem {

// Writes section "dem" (sub-sections dem.settings, dem.particles, dem.walls,
// dem.history).
void save_engine(BinaryWriter& out, const DemEngine& e);

// Reads section "dem" into e: replaces the particles, restores the settings
// (all but `threads`, which stays the caller's: a different thread count
// continues correctly but not bitwise), the wall state (positions, velocities,
// forces), time, steps, list builds and the contact history. e's walls must
// match the checkpoint's in number, names and kinds, its contact table in
// every entry; otherwise throws std::runtime_error naming the file and the
// difference. Prepares e if it was not.
void load_engine(BinaryReader& in, DemEngine& e);

}  // namespace dfmdem
