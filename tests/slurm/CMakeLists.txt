# slurm: scripts/slurm/ end to end on a real single-node Slurm (local-cluster.sh): a 4-task array
# job + dependent merge gives the one-process file bit for bit, also after cancelling a task and
# resubmitting it alone. Skipped (exit 77) where Slurm is not installed and cannot be (not root,
# apt-get fails) — except with CI=true, where it installs slurm-wlm and munge or fails.
# Root only in practice (it starts slurmctld/slurmd); RUN_SERIAL: it owns the host's Slurm.
if(TARGET pipewalker)
  add_test(NAME slurm_array
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:pipewalker> ${PROJECT_SOURCE_DIR})
  set_tests_properties(slurm_array PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE LABELS slurm)
endif()
