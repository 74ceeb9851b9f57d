paraview_add_plugin(AnimGC
  REQUIRED_ON_SERVER
  VERSION "${PROJECT_VERSION}"
  MODULES AnimGC::Bridge AnimGC::IO AnimGC::Filters
  MODULE_FILES
    "${PROJECT_SOURCE_DIR}/Bridge/vtk.module"
    "${PROJECT_SOURCE_DIR}/Readers/vtk.module"
    "${PROJECT_SOURCE_DIR}/Filters/vtk.module"
  SERVER_MANAGER_XML "${PROJECT_SOURCE_DIR}/ParaViewPlugin.xml")
