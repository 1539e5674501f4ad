# examples/slurm_batch.sbatch on a real Slurm (slurm_test.sh): a private single-node cluster
# (munged, slurmctld, slurmd as the current user, in a temporary folder, on free ports), the
# script as a 4-task array of a 6-run sweep, the shards merged by `forager report`, a resume of
# one shard and a refused array. About 30 s; skipped (exit 77) where Slurm or munge is not
# installed (scripts/setup.sh installs both). The script ends every wait 60 s before TIMEOUT, so
# it always stops its daemons itself (ctest's kill at TIMEOUT would leave them running).
add_test(NAME slurm_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:forager>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_test PROPERTIES
  LABELS "slurm;egl" TIMEOUT 300 SKIP_RETURN_CODE 77 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  ENVIRONMENT "EGL_PLATFORM=surfaceless")
