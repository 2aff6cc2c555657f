# The job's place (unit) and campaigns under Open MPI's mpirun (whole
# processes; skipped, and reported so, in a build without MPI).
# COST: CTest starts the costliest first, so these long whole-process runs
# overlap the many short tests instead of trailing after them.
mearm_add_test(cluster_test SOURCES job_place_test.cc mpi_campaign_test.cc slices_test.cc DEPS mearm::cluster
               PROPERTIES COST 300)
add_dependencies(cluster_test mearm)
if(MEARM_MPIEXEC AND TARGET mearm_cluster)
  get_target_property(defs mearm_cluster INTERFACE_COMPILE_DEFINITIONS)
  if(defs MATCHES "MEARM_HAVE_MPI")
    target_compile_definitions(cluster_test PRIVATE MEARM_TEST_MPIEXEC="${MEARM_MPIEXEC}")
  endif()
endif()
