# The pure C++ core: no VTK here (checked by the test AnimGC.CoreHasNoVTK).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET GLOBAL libzstd)
# Edgebreaker triangle connectivity (libdraco-dev).
find_package(draco CONFIG REQUIRED)

add_library(AnimGCCore STATIC
  animgc/ClusteredCodec.cpp
  animgc/Clustering.cpp
  animgc/Codec.cpp
  animgc/Corrections.cpp
  animgc/Distributed.cpp
  animgc/Container.cpp
  animgc/Lossless.cpp
  animgc/MeshConnectivity.cpp
  animgc/ObjectCodec.cpp
  animgc/Distortion.cpp
  animgc/MeshGraph.cpp
  animgc/Metrics.cpp
  animgc/Pca.cpp
  animgc/PcaCodec.cpp
  animgc/Quantizer.cpp
  animgc/RateControl.cpp
  animgc/Segmentation.cpp
  animgc/RangeCoder.cpp
  animgc/Sequence.cpp
  animgc/SpatialLayers.cpp
  animgc/SvdCodec.cpp)
add_library(AnimGC::Core ALIAS AnimGCCore)
# Linked into the plugin's shared modules.
set_target_properties(AnimGCCore PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(AnimGCCore PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(AnimGCCore PUBLIC Eigen3::Eigen PRIVATE PkgConfig::ZSTD draco::draco)
target_compile_options(AnimGCCore PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
