cb_add_test(cluster_test slurm_script_test.cpp)
target_link_libraries(cluster_test PRIVATE cb_cluster)

# A real single-node Slurm cluster (munged, slurmctld, slurmd on loopback) running a small
# flatten8 study as a 4-task job array and its merge, then the failed-shard path. Skipped (exit
# code 77) with a message where Slurm is not installed or cannot run; scripts/setup.sh installs
# it. About two minutes on two cores.
if(CLOTHBENCH_WITH_SIM)
  add_test(NAME slurm_cluster
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster_test.sh
                   $<TARGET_FILE:clothbench> ${CMAKE_CURRENT_SOURCE_DIR}/compare_runs.py)
  set_tests_properties(slurm_cluster PROPERTIES
                       SKIP_RETURN_CODE 77 TIMEOUT 900 PROCESSORS 2 RUN_SERIAL TRUE
                       ENVIRONMENT "CLOTHBENCH_DATA_DIR=${CB_BUILD_DATA_DIR}")
endif()
