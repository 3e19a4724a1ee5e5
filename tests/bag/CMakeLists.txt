# seal::bag tests: a written bag read back (counts, times, rates, sizes), the db checked with the
# sqlite3 CLI, metadata.yaml against the db, each broken-bag error, and seal-bag info as a process.
find_package(nlohmann_json REQUIRED)
seal_add_test(NAME bag_test SOURCES bag_test.cpp
  LIBS seal::bag seal::common nlohmann_json::nlohmann_json LABELS unit)
add_dependencies(bag_test seal-bag)

# seal-bag report: figures from two bags of real SEAL CDR against hand-computed values, the
# page's numbers and shape, and the tool on a run folder, a corrupt bag and bad output paths.
seal_add_test(NAME bag_report_test SOURCES bag_report_test.cpp
  LIBS seal::bag_report seal::bag seal::idl seal::common LABELS unit)
add_dependencies(bag_report_test seal-bag)
