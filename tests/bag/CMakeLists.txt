# seal::bag tests: a written bag read back (counts, times, rates, sizes), the db checked with the
# sqlite3 CLI, metadata.yaml against the db, each broken-bag error, and seal-bag info as a process.
find_package(nlohmann_json REQUIRED)
seal_add_test(NAME bag_test SOURCES bag_test.cpp
  LIBS seal::bag seal::common nlohmann_json::nlohmann_json LABELS unit)
add_dependencies(bag_test seal-bag)
