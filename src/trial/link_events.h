#pragma once
/// @file
/// A board's STATE as the trial reports it to its observers.

#include "serial/serial_backend.h"
#include "trial/observer.h"

namespace mearm::trial {

LinkState ToLinkState(const serial::SerialBackend& link, const mearm_state& state, double time_s);

}  // namespace mearm::trial
