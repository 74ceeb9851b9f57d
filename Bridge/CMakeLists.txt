# The VTK helpers the reader, the writer and the filters share: data
# conversion, the pipeline's time sweep, settings to encoder options, the
# parallel run; and the settings sub-proxy's class. The helpers speak Core
# types and are not wrapped.
set(helpers
  vtkAnimGCConversion
  vtkAnimGCEncoding
  vtkAnimGCParallel
  vtkAnimGCPipeline
  vtkAnimGCStructure)
set(helper_sources)
set(helper_headers)
foreach (helper IN LISTS helpers)
  list(APPEND helper_sources "${helper}.cxx")
  list(APPEND helper_headers "${helper}.h")
endforeach ()

vtk_module_add_module(AnimGC::Bridge
  CLASSES vtkAnimGCCompressionSettings
  SOURCES ${helper_sources}
  PRIVATE_HEADERS ${helper_headers})
vtk_module_link(AnimGC::Bridge PRIVATE AnimGC::Core)
# The other modules include the helpers' headers from here.
vtk_module_include(AnimGC::Bridge INTERFACE "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
