set(classes
  vtkAnimationCompression
  vtkAnimationDistortion
  vtkAnimationSegmentation)

vtk_module_add_module(AnimGC::Filters
  CLASSES ${classes})
vtk_module_link(AnimGC::Filters PRIVATE AnimGC::Core)
