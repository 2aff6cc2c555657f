# Campaigns over the ranks of an MPI job (Debian's Open MPI): where this
# process stands in the job (read before MPI_Init), and the trial library's
# CampaignRanks over MPI. MPI is optional: without it (or with
# -DMEARM_MPI=OFF) only the job's place is here, and a campaign started by
# mpirun with more than one rank is refused with what to install.
option(MEARM_MPI "Build campaigns over MPI ranks when an MPI is found" ON)
if(MEARM_MPI)
  find_package(MPI QUIET COMPONENTS CXX)
endif()
if(MEARM_MPI AND MPI_CXX_FOUND)
  mearm_add_library(cluster SOURCES job_place.cc mpi_ranks.cc DEPS mearm::trial PRIVATE_DEPS MPI::MPI_CXX)
  target_compile_definitions(mearm_cluster PUBLIC MEARM_HAVE_MPI=1)
  set(MEARM_MPIEXEC ${MPIEXEC_EXECUTABLE} CACHE INTERNAL "mpirun, for the tests")
else()
  mearm_add_library(cluster SOURCES job_place.cc DEPS mearm::trial)
endif()
