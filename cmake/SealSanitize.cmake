# SEAL_SANITIZE build (`make asan`, build-asan): every project target, generated IDL code and
# tools included, compiled and linked with AddressSanitizer + UndefinedBehaviorSanitizer (gcc or
# clang). LibTorch, Fast DDS and OpenCV are prebuilt and stay uninstrumented; ASan still sees
# their heap through its malloc. A UBSan report is fatal (-fno-sanitize-recover), so a test that
# triggers one fails instead of printing and passing.
# SEAL_TSAN build (`make tsan`, build-tsan): the same with ThreadSanitizer. Accesses inside the
# uninstrumented libraries are not seen, their locks are (TSan intercepts pthread), so a race
# between our code and a Fast DDS thread calling back into it is reported.
if(SEAL_FUZZ)
  message(FATAL_ERROR "SEAL_SANITIZE / SEAL_TSAN and SEAL_FUZZ are separate builds: pick one")
endif()
if(SEAL_SANITIZE AND SEAL_TSAN)
  message(FATAL_ERROR "ThreadSanitizer cannot be combined with AddressSanitizer: pick one")
endif()

# RelWithDebInfo at -O1: readable stacks and a faster cold compile than -O2; NDEBUG as in the
# Release build, so inline code from LibTorch's headers matches the library it was built as.
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O1 -g -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g -DNDEBUG")
if(SEAL_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
  # The missing pthread_mutex_clocklock interceptor (tests/sanitizers/tsan_clocklock.cpp), in and
  # exported from every executable and shared library linked after this point.
  add_library(seal_tsan_clocklock STATIC ${PROJECT_SOURCE_DIR}/tests/sanitizers/tsan_clocklock.cpp)
  link_libraries(-Wl,--undefined=pthread_mutex_clocklock
                 -Wl,--export-dynamic-symbol=pthread_mutex_clocklock seal_tsan_clocklock)
else()
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Instrumented code runs 2-3x (TSan: 5-15x) slower: seal_add_test scales each test's timeout.
if(SEAL_TSAN)
  set(SEAL_TEST_TIMEOUT_FACTOR 6)
else()
  set(SEAL_TEST_TIMEOUT_FACTOR 3)
endif()
