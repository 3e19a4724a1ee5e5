# Agents tests: scenario files (unit) and end-to-end runs through seal-launch (e2e).
seal_add_test(NAME agents_scenario_test SOURCES scenario_test.cpp LIBS seal::agents LABELS unit)
