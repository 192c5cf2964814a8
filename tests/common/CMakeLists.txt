hilbench_gtest(common_tests SOURCES config_test.cpp plumbing_test.cpp mapped_log_test.cpp enum_table_test.cpp binomial_bounds_test.cpp LIBS hilbench::config hilbench::common hilbench_test_support)
