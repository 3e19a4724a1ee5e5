# seal-bag: the thin main over seal::bag (bag/): `seal-bag info BAG`.
find_package(CLI11 REQUIRED)
add_executable(seal-bag seal_bag.cpp)
target_link_libraries(seal-bag PRIVATE seal::bag seal::common CLI11::CLI11)
seal_set_warnings(seal-bag)
