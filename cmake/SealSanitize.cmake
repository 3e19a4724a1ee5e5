# SEAL_SANITIZE build (`make asan`, build-asan): every project target, generated IDL code and
# tools included, compiled and linked with AddressSanitizer + UndefinedBehaviorSanitizer (gcc or
# clang). LibTorch, Fast DDS and OpenCV are prebuilt and stay uninstrumented; ASan still sees
# their heap through its malloc. A UBSan report is fatal (-fno-sanitize-recover), so a test that
# triggers one fails instead of printing and passing.
if(SEAL_FUZZ)
  message(FATAL_ERROR "SEAL_SANITIZE and SEAL_FUZZ are separate builds: pick one")
endif()

# RelWithDebInfo at -O1: readable stacks and a faster cold compile than -O2; NDEBUG as in the
# Release build, so inline code from LibTorch's headers matches the library it was built as.
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O1 -g -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g -DNDEBUG")
set(SEAL_SANITIZERS address,undefined)
add_compile_options(-fsanitize=${SEAL_SANITIZERS} -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer)
add_link_options(-fsanitize=${SEAL_SANITIZERS})

# Instrumented code runs 2-3x slower: seal_add_test scales each test's timeout by this.
set(SEAL_TEST_TIMEOUT_FACTOR 3)
