seal_add_test(NAME metrics_planning_test SOURCES planning_test.cpp LIBS seal::metrics LABELS unit)
seal_add_test(NAME metrics_compare_test SOURCES compare_test.cpp LIBS seal::metrics LABELS unit)
