# VTK-level tests: the plugin's classes driven by plain VTK pipelines.
add_executable(TestAnimGCPipeline TestAnimGCPipeline.cxx)
target_link_libraries(TestAnimGCPipeline PRIVATE
  AnimGC::Bridge AnimGC::IO AnimGC::Filters AnimGC::Core
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::IOXML)
foreach (case IN ITEMS WriterReaderRoundTrip FilterMatchesFile UnstructuredGridRoundTrip
                       ChangingTopologyMakesBlocks SameCellsAgreesWithConversion NonFiniteIsAnError CorruptFilesAreErrors SingleStep
                       EmptyStepIsAskedAgain LostStepIsAnError SeriesReaderReadsAhead)
  add_test(NAME VTK.${case} COMMAND TestAnimGCPipeline ${case} "${CMAKE_CURRENT_BINARY_DIR}/${case}")
endforeach ()

# The XML's defaults and ranges against the VTK classes and the Core's.
add_executable(TestDefaultsMirrorCore TestDefaultsMirrorCore.cxx)
target_link_libraries(TestDefaultsMirrorCore PRIVATE
  AnimGC::Bridge AnimGC::Filters AnimGC::Core VTK::CommonCore VTK::IOXMLParser)
add_test(NAME VTK.DefaultsMirrorCore COMMAND TestDefaultsMirrorCore "${PROJECT_SOURCE_DIR}/ParaViewPlugin.xml")
