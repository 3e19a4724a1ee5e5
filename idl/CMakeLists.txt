# seal::idl — wire types generated from msg/seal_msgs.idl by fastddsgen at build time, plus
# topic-name constants and per-topic QoS presets.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

set(SEAL_IDL_FILE ${CMAKE_CURRENT_SOURCE_DIR}/msg/seal_msgs.idl)
set(SEAL_IDL_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated/seal_msgs)
set(SEAL_IDL_GEN
  ${SEAL_IDL_GEN_DIR}/seal_msgs.h ${SEAL_IDL_GEN_DIR}/seal_msgs.cxx
  ${SEAL_IDL_GEN_DIR}/seal_msgsPubSubTypes.h ${SEAL_IDL_GEN_DIR}/seal_msgsPubSubTypes.cxx)
add_custom_command(
  OUTPUT ${SEAL_IDL_GEN}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SEAL_IDL_GEN_DIR}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -d ${SEAL_IDL_GEN_DIR} ${SEAL_IDL_FILE}
  DEPENDS ${SEAL_IDL_FILE}
  COMMENT "fastddsgen: generating C++ wire types from seal_msgs.idl"
  VERBATIM)

# Generated code: compiled without the project's warnings.
add_library(seal_idl_generated STATIC
  ${SEAL_IDL_GEN_DIR}/seal_msgs.cxx ${SEAL_IDL_GEN_DIR}/seal_msgsPubSubTypes.cxx)
target_include_directories(seal_idl_generated SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(seal_idl_generated PUBLIC fastrtps fastcdr)
set_target_properties(seal_idl_generated PROPERTIES POSITION_INDEPENDENT_CODE ON)

find_package(ZLIB REQUIRED)
seal_add_library(idl SOURCES src/qos.cpp src/time.cpp src/integrity.cpp
  PUBLIC seal_idl_generated fastrtps fastcdr PRIVATE ZLIB::ZLIB)

# The IDL path, for other vendors' code generators (tests/dds interop with Cyclone's idlc).
set(SEAL_IDL_FILE ${SEAL_IDL_FILE} PARENT_SCOPE)
