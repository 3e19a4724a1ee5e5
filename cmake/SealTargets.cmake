# Helpers shared by every SEAL-V2X component.
#
# seal_set_warnings(<target>) turns on the project's warning set for a target the project owns
# (never for generated code, which is compiled with warnings off).
function(seal_set_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>
    $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>  # clang has no -Wshadow=local
    $<$<CXX_COMPILER_ID:GNU,Clang>:-Wnon-virtual-dtor -Wcast-align -Wnull-dereference
      -Wimplicit-fallthrough>)
  if(SEAL_WERROR)
    target_compile_options(${target} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Werror>)
  endif()
endfunction()

# seal_label_targets(<labels> <targets...>) records targets that the tests of any of <labels>
# need built; seal_add_label_target(<name> <labels...>) then adds the target <name> building the
# targets recorded for those labels (plus each test's own add_dependencies), and nothing else.
function(seal_label_targets labels)
  foreach(label IN LISTS labels)
    set_property(GLOBAL APPEND PROPERTY SEAL_LABEL_TARGETS_${label} ${ARGN})
  endforeach()
endfunction()

function(seal_add_label_target name)
  set(targets)
  foreach(label IN LISTS ARGN)
    get_property(t GLOBAL PROPERTY SEAL_LABEL_TARGETS_${label})
    list(APPEND targets ${t})
  endforeach()
  list(REMOVE_DUPLICATES targets)
  add_custom_target(${name})
  add_dependencies(${name} ${targets})
endfunction()

# seal_add_test(NAME <name> SOURCES <src...> LIBS <libs...> LABELS <labels...> [TIMEOUT s])
# builds one GoogleTest executable linked against the component targets (never recompiling their
# sources) and registers it with ctest under the given labels.
function(seal_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  seal_set_warnings(${T_NAME})
  set_target_properties(${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  if(SEAL_TEST_TIMEOUT_FACTOR)
    math(EXPR T_TIMEOUT "${T_TIMEOUT} * ${SEAL_TEST_TIMEOUT_FACTOR}")
  endif()
  seal_label_targets("${T_LABELS}" ${T_NAME})
  add_test(NAME ${T_NAME} COMMAND ${T_NAME})
  set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "SEAL_SOURCE_DIR=${PROJECT_SOURCE_DIR};SEAL_BIN_DIR=${CMAKE_BINARY_DIR}/bin")
endfunction()

# seal_embed_text(<target> <file> <symbol>) compiles a text file (a JSON Schema, say) into
# <target>: `#include "seal_embedded/<symbol>.hpp"` gives `seal::embedded::<symbol>`, a
# std::string_view of the file's contents. Editing the file re-runs the configure step.
function(seal_embed_text target file symbol)
  get_filename_component(path "${file}" ABSOLUTE)
  file(READ "${path}" SEAL_EMBED_CONTENT)
  set(SEAL_EMBED_SYMBOL "${symbol}")
  set(SEAL_EMBED_SOURCE "${file}")
  set(out_dir "${CMAKE_CURRENT_BINARY_DIR}/seal_embedded_${target}")
  configure_file("${PROJECT_SOURCE_DIR}/cmake/embedded.hpp.in" "${out_dir}/seal_embedded/${symbol}.hpp" @ONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${path}")
  target_include_directories(${target} PRIVATE "${out_dir}")
endfunction()

# seal_add_library(<name> SOURCES <src...> [PUBLIC <libs...>] [PRIVATE <libs...>]) adds the static
# library seal_<name> with the alias seal::<name>, its include/ folder as public headers, its
# links and the project's warnings: the shape every component's library has.
function(seal_add_library name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(seal_${name} STATIC ${L_SOURCES})
  add_library(seal::${name} ALIAS seal_${name})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_include_directories(seal_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  endif()
  target_link_libraries(seal_${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
  seal_set_warnings(seal_${name})
endfunction()
