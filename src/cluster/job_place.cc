#include "cluster/job_place.h"

#include <cerrno>
#include <cstdlib>
#include <stdexcept>

namespace mearm::cluster {

namespace {

// The variable's value as an int in [lo, hi], or -1 when it is not set.
int ReadCount(const char* name, int lo, int hi) {
  const char* text = std::getenv(name);
  if (!text) return -1;
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(text, &end, 10);
  if (*text == '\0' || *end != '\0' || errno == ERANGE || value < lo || value > hi) {
    throw std::invalid_argument(std::string(name) + "='" + text + "' must be an integer in " + std::to_string(lo) +
                                ".." + std::to_string(hi) + ": start ranks with mpirun, which sets it");
  }
  return static_cast<int>(value);
}

}  // namespace

JobPlace PlaceFromEnvironment() {
  constexpr int kMax = 65536;
  const int rank = ReadCount("OMPI_COMM_WORLD_RANK", 0, kMax - 1);
  const int size = ReadCount("OMPI_COMM_WORLD_SIZE", 1, kMax);
  if (rank < 0 && size < 0) return {};
  if (rank < 0 || size < 0) {
    throw std::invalid_argument(std::string(rank < 0 ? "OMPI_COMM_WORLD_RANK" : "OMPI_COMM_WORLD_SIZE") +
                                " is not set but " + (rank < 0 ? "OMPI_COMM_WORLD_SIZE" : "OMPI_COMM_WORLD_RANK") +
                                " is: start ranks with mpirun, which sets both");
  }
  if (rank >= size) {
    throw std::invalid_argument("OMPI_COMM_WORLD_RANK=" + std::to_string(rank) + " must be below OMPI_COMM_WORLD_SIZE=" +
                                std::to_string(size) + ": start ranks with mpirun, which sets both");
  }
  return {.rank = rank, .ranks = size, .launched = true};
}

#ifndef MEARM_HAVE_MPI
bool HaveMpi() { return false; }

std::unique_ptr<trial::CampaignRanks> JoinMpiJob(const JobPlace&) {
  throw std::runtime_error("this mearm was built without MPI: install libopenmpi-dev and openmpi-bin and build again "
                           "(README: Optional features), or run without mpirun");
}
#endif

}  // namespace mearm::cluster
