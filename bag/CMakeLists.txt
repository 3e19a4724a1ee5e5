# seal::bag — record/replay storage in the ROS 2 bag format (rosbag2 sqlite3 storage of Humble:
# a folder with metadata.yaml and <name>_0.db3): Writer, Reader and the info() summary that
# seal-bag prints. Plain C++ over SQLite and yaml-cpp: it stores the serialized CDR bytes it is
# given, so it needs neither Fast DDS nor LibTorch.
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json REQUIRED)
seal_add_library(bag
  SOURCES src/sqlite.cpp src/metadata.cpp src/writer.cpp src/reader.cpp src/info.cpp
  PRIVATE seal::common SQLite::SQLite3 nlohmann_json::nlohmann_json)
