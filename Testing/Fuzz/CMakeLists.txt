# The decoder fuzzer: a build of its own with clang and libFuzzer
# (scripts/fuzz.sh configures it: cmake -S Testing/Fuzz -B build-fuzz
# -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14).
cmake_minimum_required(VERSION 3.16)
project(AnimGCFuzz LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if (NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "AnimGC fuzzing needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
endif ()
# The Core instrumented for coverage, with ASan and UBSan; libFuzzer's main in the target only.
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
# libFuzzer's convention: the container skips its CRC check, so that mutations reach the decoders.
add_compile_definitions(FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
add_link_options(-fsanitize=address,undefined)
add_subdirectory("${CMAKE_CURRENT_SOURCE_DIR}/../../Core" Core)
add_executable(animgc_fuzz_decoder FuzzDecoder.cxx)
target_link_libraries(animgc_fuzz_decoder PRIVATE AnimGC::Core)
target_link_options(animgc_fuzz_decoder PRIVATE -fsanitize=fuzzer)
