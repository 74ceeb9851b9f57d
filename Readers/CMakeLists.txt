set(classes
  vtkAnimGCReader
  vtkAnimGCSeriesReader
  vtkAnimGCWriter)

vtk_module_add_module(AnimGC::IO
  CLASSES ${classes})
vtk_module_link(AnimGC::IO PRIVATE AnimGC::Core)
