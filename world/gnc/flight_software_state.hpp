// The records the flight software's saved state is made of: each struct's fields in one list,
// for scenario::StateIo to write or read (world/scenario/state_record.hpp).
#pragma once

#include "world/gnc/entry_predictor.hpp"
#include "world/gnc/nav_state.hpp"
#include "world/mars/frames.hpp"
#include "world/scenario/state_record.hpp"

namespace drm1 {

void exchange(scenario::StateIo& io, mars::Geo& g);
void exchange(scenario::StateIo& io, GroundTarget& t);
void exchange(scenario::StateIo& io, NavState& n);
void exchange(scenario::StateIo& io, EntryPrediction& p);

/// An optional record: a presence flag, then its fields.
template <class T>
void exchange(scenario::StateIo& io, std::optional<T>& v) {
  bool has = v.has_value();
  io.value(has);
  if (!has) {
    v.reset();
    return;
  }
  if (!v) v.emplace();
  exchange(io, *v);
}

}  // namespace drm1
