# The pure C++ core: no VTK here (checked by the test AnimGC.CoreHasNoVTK).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET GLOBAL libzstd)
# Edgebreaker triangle connectivity (libdraco-dev).
find_package(draco CONFIG REQUIRED)
find_package(Threads REQUIRED)
# Lanczos for the leading eigenpairs of large Gram matrices (libspectra-dev, header-only).
find_package(spectra CONFIG REQUIRED)

add_library(AnimGCCore STATIC
  animgc/DataTree.cpp
  animgc/Rate.cpp
  animgc/Sequence.cpp
  animgc/Windows.cpp
  animgc/analysis/Clustering.cpp
  animgc/analysis/FrequentDirections.cpp
  animgc/analysis/MeshGraph.cpp
  animgc/analysis/Pca.cpp
  animgc/analysis/Segmentation.cpp
  animgc/coding/CountedCoder.cpp
  animgc/coding/MeshConnectivity.cpp
  animgc/coding/Quantizer.cpp
  animgc/coding/RangeCoder.cpp
  animgc/encoder/DistributedEncoder.cpp
  animgc/encoder/RateControl.cpp
  animgc/encoder/SequenceEncoder.cpp
  animgc/encoder/SharedCoefficients.cpp
  animgc/encoder/TrackedObjectEncoder.cpp
  animgc/file/FileAppender.cpp
  animgc/file/FileReader.cpp
  animgc/file/FileWriter.cpp
  animgc/file/SideChunks.cpp
  animgc/format/Container.cpp
  animgc/format/FileHeader.cpp
  animgc/format/Lossless.cpp
  animgc/methods/ArrayBounds.cpp
  animgc/methods/ArrayCoder.cpp
  animgc/methods/ArrayCodec.cpp
  animgc/methods/MeshTraversal.cpp
  animgc/methods/PredictiveArrayCodec.cpp
  animgc/methods/ClusteredCodec.cpp
  animgc/methods/ClusteredMethod.cpp
  animgc/methods/CoefficientPrediction.cpp
  animgc/methods/Corrections.cpp
  animgc/methods/GeometryMethod.cpp
  animgc/methods/MethodTable.cpp
  animgc/methods/ObjectMethods.cpp
  animgc/methods/PcaCodec.cpp
  animgc/methods/PcaMethod.cpp
  animgc/methods/SpatialLayers.cpp
  animgc/methods/SvdCodec.cpp
  animgc/methods/SvdMethod.cpp
  animgc/metrics/Aisted.cpp
  animgc/metrics/ArrayErrors.cpp
  animgc/metrics/Distortion.cpp
  animgc/metrics/Dmpd.cpp
  animgc/metrics/Hausdorff.cpp
  animgc/metrics/KGError.cpp
  animgc/metrics/Pooling.cpp
  animgc/metrics/Sted.cpp
  animgc/parallel/Communicator.cpp
  animgc/parallel/PieceAssembly.cpp
  animgc/parallel/Threads.cpp)
add_library(AnimGC::Core ALIAS AnimGCCore)
# Linked into the plugin's shared modules.
set_target_properties(AnimGCCore PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(AnimGCCore PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(AnimGCCore PUBLIC Eigen3::Eigen PRIVATE PkgConfig::ZSTD draco::draco Spectra::Spectra Threads::Threads)
target_compile_options(AnimGCCore PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
# The least-squares prediction must round alike in the encoder and every
# decoder: IEEE double operations in the source's order, no fused multiply-add.
set_source_files_properties(animgc/methods/CoefficientPrediction.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>")
