cmake_minimum_required(VERSION 3.25)
project(hem VERSION 0.1.0 DESCRIPTION "Hydraulic engine mount measurement, identification and modelling"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HEM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HEM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HEM_BUILD_BENCHMARKS "Build the Google Benchmark programs in tests/bench" ON)
option(HEM_BUILD_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; preset fuzz)" OFF)
# Unity builds of the libraries and test programs: a clean build takes a third of the CPU time
# (their headers' inline code, httplib's and nlohmann's above all, is compiled once per program
# instead of once per file). OFF while editing one file of a large program over and over.
option(HEM_UNITY_BUILD "Compile each library and test program in unity batches" ON)

# Every target of ours compiles with these; third-party headers come in as system headers.
# (-Wnull-dereference is left out: GCC 12 reports false positives inside libstdc++ at -O3.)
add_library(hem_warnings INTERFACE)
target_compile_options(hem_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                              -Wcast-align -Woverloaded-virtual
                                              -Wdouble-promotion -Wformat=2 -Werror)

if(HEM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(core)
add_subdirectory(db)
add_subdirectory(server)

if(HEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# libFuzzer's programs (preset fuzz), or, in the sanitizer build of the tests, the targets
# replayed on their seeds as tests (tests/fuzz/CMakeLists.txt).
if(HEM_BUILD_FUZZ OR (HEM_BUILD_TESTS AND HEM_SANITIZE))
  add_subdirectory(tests/fuzz)
endif()
