# seal-bag: the thin main over seal::bag (bag/): `seal-bag info BAG` and `seal-bag report`.
find_package(CLI11 REQUIRED)
# The report (report.hpp): figures from bags and their HTML page. It decodes the SEAL wire types
# (seal::idl: Fast DDS type supports), which seal::bag itself does not need; no LibTorch.
add_library(seal_bag_report STATIC report.cpp report_html.cpp)
add_library(seal::bag_report ALIAS seal_bag_report)
target_include_directories(seal_bag_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(seal_bag_report PUBLIC seal::bag PRIVATE seal::idl seal::common)
seal_set_warnings(seal_bag_report)

add_executable(seal-bag seal_bag.cpp)
target_link_libraries(seal-bag PRIVATE seal::bag seal::bag_report seal::common CLI11::CLI11)
seal_set_warnings(seal-bag)
