#include "trial/link_events.h"

namespace mearm::trial {

LinkState ToLinkState(const serial::SerialBackend& link, const mearm_state& state, double time_s) {
  LinkState s;
  s.time_s = time_s;
  s.applied_deg = link.AppliedDegrees(state);
  s.armed = state.flags & MEARM_FLAG_ARMED;
  s.holding = state.flags & MEARM_FLAG_HOLDING;
  s.detached = state.flags & MEARM_FLAG_DETACHED;
  s.estop = state.flags & MEARM_FLAG_ESTOP;
  s.reset_cause = link.hello().reset_cause;
  s.round_trips = link.stats().round_trips;
  s.last_round_trip_ms = 1e3 * link.stats().last_round_trip_s;
  s.max_round_trip_ms = 1e3 * link.stats().max_round_trip_s;
  return s;
}

}  // namespace mearm::trial
