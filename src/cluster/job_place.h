#pragma once
/// @file
/// Where this process stands in an MPI job, read from the launcher's
/// environment before MPI_Init, so that a rank can fork its workers first
/// (Open MPI does not support fork() after MPI_Init). Open MPI's `mpirun`
/// sets OMPI_COMM_WORLD_RANK and OMPI_COMM_WORLD_SIZE; without them this
/// process is rank 0 of 1 and MPI is never started.

#include <memory>
#include <string>

#include "trial/ranks.h"

namespace mearm::cluster {

struct JobPlace {
  int rank = 0;
  int ranks = 1;
  bool launched = false;  ///< started by mpirun
};

/// Throws std::invalid_argument naming the variable when the launcher's
/// variables are not a rank below a size (not integers, one without the other).
JobPlace PlaceFromEnvironment();

/// True when this build can join MPI jobs.
bool HaveMpi();

/// Joins the job (MPI_Init) as `place` says; checks MPI agrees. Throws
/// std::runtime_error when this build has no MPI.
std::unique_ptr<trial::CampaignRanks> JoinMpiJob(const JobPlace& place);

}  // namespace mearm::cluster
