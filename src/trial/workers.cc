#include "trial/workers.h"

#include <cstdlib>
#include <fstream>

#include "trial/run_trial.h"

namespace mearm::trial {

int ThreadCount() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("Threads:", 0) == 0) return std::atoi(line.c_str() + 8);
  }
  return 1;
}

void CheckCanForkWorkers(const std::string& who) {
  if (const int threads = ThreadCount(); threads > 1) {
    throw TrialError(who + ": its worker processes are forked, and this process already runs " +
                     std::to_string(threads) + " threads (it has rendered): start the workers before anything renders");
  }
}

}  // namespace mearm::trial
