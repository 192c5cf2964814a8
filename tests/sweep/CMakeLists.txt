# Sweeps as Slurm campaigns on a real two-node cluster on localhost
# (munged, slurmctld, two slurmd in a scratch folder). Label "cluster": not
# in the sanitizer trees (the campaign's code runs there in the sweep
# tests; the daemons are Debian's). COST: it mostly waits on Slurm's
# timeouts (a lost node is noticed after seconds), so it starts first and
# the other tests fill the cores meanwhile.
add_test(NAME sweep_slurm_cluster COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:hilbench>
  ${PROJECT_SOURCE_DIR}/scenarios/sweeps/gust_seeds_20.yaml)
set_tests_properties(sweep_slurm_cluster PROPERTIES LABELS cluster SKIP_RETURN_CODE 77 TIMEOUT 300 RESOURCE_LOCK slurm COST 80)
