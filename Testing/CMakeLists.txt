find_package(GTest REQUIRED)

add_executable(AnimGCCoreTests
  Core/TestBlocks.cxx
  Core/TestClustering.cxx
  Core/TestArrayCodec.cxx
  Core/TestContainer.cxx
  Core/TestCountedCoder.cxx
  Core/TestDistortion.cxx
  Core/TestHausdorff.cxx
  Core/TestMeshConnectivity.cxx
  Core/TestMeshTraversal.cxx
  Core/TestMethods.cxx
  Core/TestPca.cxx
  Core/TestPrediction.cxx
  Core/TestRangeCoder.cxx
  Core/TestRateControl.cxx
  Core/TestSegmentation.cxx
  Core/TestSharedCoefficients.cxx
  Core/TestStaticPoints.cxx
  Core/TestDataTree.cxx
  Core/TestSvd.cxx
  Core/TestFuzzRegressions.cxx
  Core/TestHostileInput.cxx
  Core/TestPieces.cxx
  Core/TestDistributed.cxx
  Core/TestThreads.cxx
  Core/TestTrajectoryMatrix.cxx)
# draco: a test writes Draco streams itself to compare with the coder's.
find_package(draco CONFIG REQUIRED)
target_link_libraries(AnimGCCoreTests PRIVATE AnimGC::Core GTest::gtest GTest::gtest_main draco::draco)
target_compile_definitions(AnimGCCoreTests PRIVATE
  ANIMGC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ANIMGC_FUZZ_REGRESSIONS="${CMAKE_CURRENT_SOURCE_DIR}/Fuzz/regressions"
  ANIMGC_DISTORTION_REFERENCE="${CMAKE_CURRENT_SOURCE_DIR}/Python/data/distortion_reference.tsv")

# The fuzzer's seed corpus (scripts/fuzz.sh; the fuzzer itself is built with clang in Fuzz/).
add_executable(animgc_fuzz_seeds Fuzz/MakeSeeds.cxx)
target_link_libraries(animgc_fuzz_seeds PRIVATE AnimGC::Core)
gtest_discover_tests(AnimGCCoreTests TEST_PREFIX "Core." DISCOVERY_TIMEOUT 60)

# The TTK rule: Core stays free of VTK.
add_test(NAME AnimGC.CoreHasNoVTK
  COMMAND ${CMAKE_COMMAND} -DCORE_DIR=${PROJECT_SOURCE_DIR}/Core -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckCoreHasNoVTK.cmake)
# Its folders are layers: no include from a lower one into a higher one.
add_test(NAME AnimGC.CoreLayersByDirection
  COMMAND ${CMAKE_COMMAND} -DCORE_DIR=${PROJECT_SOURCE_DIR}/Core -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckCoreLayers.cmake)

# The per-proxy documentation page is generated from the XML and stays current.
find_package(Python3 COMPONENTS Interpreter)
if (Python3_Interpreter_FOUND)
  add_test(NAME Docs.filter_pages COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/Docs/test_filter_pages.py")
endif ()

if (ANIMGC_BUILD_PLUGIN)
  add_subdirectory(Cxx)
  add_subdirectory(Python)
endif ()
