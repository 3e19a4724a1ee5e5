# seal-closedloop: closed-loop evaluations in process (docs/closed-loop.md).
add_executable(seal-closedloop seal_closedloop.cpp)
target_link_libraries(seal-closedloop PRIVATE seal::closedloop_model seal::model seal::common CLI11::CLI11)
seal_set_warnings(seal-closedloop)
