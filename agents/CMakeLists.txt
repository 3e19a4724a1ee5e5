# seal::agents — DDS participant setup, RSU and vehicle agents (issues 2, 7, 9).
add_library(seal_agents STATIC
  src/participant.cpp)
add_library(seal::agents ALIAS seal_agents)
target_include_directories(seal_agents PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seal_agents PUBLIC seal::idl fastrtps)
seal_set_warnings(seal_agents)
