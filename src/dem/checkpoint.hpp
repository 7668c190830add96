// reactdem DEM: checkpoints, the whole DemState (state.hpp) as bytes, so that a run resumed from
// one equals the uninterrupted run bit for bit: parameters, particles and bonds (through their
// field tables), bond incremental forces and moments, contact history on every neighbour entry and
// wall candidate, walls and servo state, neighbour-list reference positions, bond index, ids,
// clock, events and counters.
//
// Format (written here, not by HDF5: src/dem links no I/O library, and a byte image of the state
// is what bit-identity needs): "RDEMCKPT", a format version (u32), then each field in a fixed
// order as a tag (u32 length + name) and a payload (u64 byte count + raw little-endian bytes of
// doubles and integers). Reading checks every tag and length, so a truncated, damaged or foreign
// buffer is refused with the field it failed at. The caller writes the bytes atomically.
#pragma once
#include <vector>

#include "dem/state.hpp"

namespace rd::dem {

inline constexpr unsigned kCheckpointVersion = 3;  // 2: the mineral table (params.minerals), cement fractions by up to kMaxMinerals; 3: pair blocks (NeighborList::block_shift), cross-block loads by reverse slot. Format 2 is still read (read_pairs_format2; tests/data/format2)

/// The fields of one bond-break event for an archive (common/archive.hpp; A writes or reads,
/// and a read cause outside BreakCause is refused).
template <class A, class E> void io_event(A& a, E& e) {
  a.io("event.bond_id", e.bond_id);
  a.io("event.particle_i", e.particle_i);
  a.io("event.particle_j", e.particle_j);
  a.io("event.time", e.time);
  a.io("event.position", e.position);
  a.io("event.cause", e.cause);
  if constexpr (A::reading)
    if (e.cause > BreakCause::removed) a.fail("event.cause", "an unknown break cause");
}

std::vector<char> write_checkpoint(const DemState& s);
/// InputError naming the field when the buffer is not a checkpoint of this version.
DemState read_checkpoint(const std::vector<char>& bytes);

}  // namespace rd::dem
