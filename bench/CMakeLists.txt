# Codec-only timing and memory, fed by bench/run_benchmarks.py.
add_executable(animgc_bench animgc_bench.cpp)
target_link_libraries(animgc_bench PRIVATE AnimGC::Core)

# Rate-distortion benchmark against the peers (bench/run_rd.py), built when
# their Debian packages are present (scripts/install-deps.sh installs them).
find_package(draco CONFIG QUIET)
find_package(meshoptimizer CONFIG QUIET)
find_library(ZFP_LIBRARY zfp)
find_path(ZFP_INCLUDE_DIR zfp.h)
if (draco_FOUND AND meshoptimizer_FOUND AND ZFP_LIBRARY AND ZFP_INCLUDE_DIR)
  add_executable(rd_bench rd_bench.cpp)
  target_include_directories(rd_bench PRIVATE ${ZFP_INCLUDE_DIR} ${draco_INCLUDE_DIRS})
  target_link_libraries(rd_bench PRIVATE AnimGC::Core ${ZFP_LIBRARY} meshoptimizer::meshoptimizer
    PkgConfig::ZSTD)
  if (TARGET draco::draco)
    target_link_libraries(rd_bench PRIVATE draco::draco)
  else ()
    target_link_libraries(rd_bench PRIVATE ${draco_LIBRARIES})
  endif ()
else ()
  message(STATUS "AnimGC: rd_bench not built (needs libdraco-dev, libmeshoptimizer-dev, libzfp-dev)")
endif ()

# The scalable SVD codec's layer tables and the B-against-A comparison (bench/run_svd.py).
add_executable(svd_bench svd_bench.cpp)
target_link_libraries(svd_bench PRIVATE AnimGC::Core)

# Eigen's products against a CBLAS (OpenBLAS when installed: libopenblas-dev)
# on the encoder's shapes (docs/BENCHMARKS.md, "Matrix products"); the Core
# itself uses Eigen alone.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_executable(gemm_bench gemm_bench.cpp)
target_link_libraries(gemm_bench PRIVATE Eigen3::Eigen)
find_library(OPENBLAS_LIBRARY openblas)
if (OPENBLAS_LIBRARY)
  target_compile_definitions(gemm_bench PRIVATE ANIMGC_GEMM_CBLAS)
  target_link_libraries(gemm_bench PRIVATE ${OPENBLAS_LIBRARY})
endif ()
# The same with Eigen's AVX2/FMA kernels (runs on CPUs with AVX2 only; the
# Core is built for the x86-64 baseline, SSE2).
add_executable(gemm_bench_avx2 gemm_bench.cpp)
target_link_libraries(gemm_bench_avx2 PRIVATE Eigen3::Eigen)
target_compile_options(gemm_bench_avx2 PRIVATE -mavx2 -mfma)
