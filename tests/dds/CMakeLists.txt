# DDS loopback and interoperability tests (label dds). Domains: loopback 10..29, interop 30..39.
seal_add_test(NAME idl_qos_test SOURCES qos_test.cpp LIBS seal::idl LABELS unit)
seal_add_test(NAME idl_integrity_test SOURCES integrity_test.cpp LIBS seal::idl LABELS unit)

add_executable(seal-dds-echo dds_echo.cpp)
target_link_libraries(seal-dds-echo PRIVATE seal::agents)
seal_set_warnings(seal-dds-echo)
set_target_properties(seal-dds-echo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

seal_add_test(NAME dds_loopback_test SOURCES loopback_test.cpp LIBS seal::agents seal::channel LABELS dds TIMEOUT 300)
target_compile_definitions(dds_loopback_test PRIVATE SEAL_DDS_ECHO="$<TARGET_FILE:seal-dds-echo>")
add_dependencies(dds_loopback_test seal-dds-echo)

# Second vendor: Cyclone DDS peer from the same IDL.
find_package(CycloneDDS REQUIRED)
idlc_generate(TARGET seal_cyclone_msgs FILES ${SEAL_IDL_FILE} DEFAULT_EXTENSIBILITY final)
add_executable(seal-cyclone-peer cyclone_peer.c)
target_link_libraries(seal-cyclone-peer PRIVATE seal_cyclone_msgs CycloneDDS::ddsc)
set_target_properties(seal-cyclone-peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

seal_add_test(NAME dds_interop_test SOURCES interop_test.cpp LIBS seal::agents LABELS dds TIMEOUT 120)
target_compile_definitions(dds_interop_test PRIVATE SEAL_CYCLONE_PEER="$<TARGET_FILE:seal-cyclone-peer>")
add_dependencies(dds_interop_test seal-cyclone-peer)
