# Sweeps as Slurm campaigns on a real single-node cluster on localhost
# (munged, slurmctld, slurmd in a scratch folder). Label "cluster": not in
# the sanitizer trees (the campaign's code runs there in the unit tests;
# the daemons are Debian's).
add_test(NAME sweep_slurm_cluster COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:hilbench>
  ${PROJECT_SOURCE_DIR}/scenarios/sweeps/gust_seeds_20.yaml)
set_tests_properties(sweep_slurm_cluster PROPERTIES LABELS cluster SKIP_RETURN_CODE 77 TIMEOUT 300 RESOURCE_LOCK slurm)
