#pragma once
/// @file
/// Worker processes (a campaign's, a pick map's) are forked: a fork keeps
/// none of this process's threads but every lock they held, so a worker of
/// a process that has rendered (the renderer's threads) hangs on its first
/// frame. Forking is refused then, with a line that says so.

#include <string>

namespace mearm::trial {

/// This process's threads (/proc/self/status).
int ThreadCount();

/// Throws TrialError ("WHO: ...") when this process runs more than one
/// thread, so that its forked workers would hang.
void CheckCanForkWorkers(const std::string& who);

}  // namespace mearm::trial
