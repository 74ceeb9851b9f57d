cmake_minimum_required(VERSION 3.16)
project(AnimGC VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

option(BUILD_SHARED_LIBS "Build shared libraries (required for a loadable plugin)" ON)
option(ANIMGC_BUILD_PLUGIN "Build the ParaView plugin (needs ParaView development files)" ON)
set(ANIMGC_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined (scripts/sanitize.sh)")
if (ANIMGC_SANITIZE)
  add_compile_options(-fsanitize=${ANIMGC_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${ANIMGC_SANITIZE})
endif ()
include(CTest)

# Everything ends up under build/bin and build/lib so the launchers find it.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")

add_subdirectory(Core)
add_subdirectory(Tools)
add_subdirectory(bench)

if (ANIMGC_BUILD_PLUGIN)
  find_package(ParaView REQUIRED)
  if (NOT BUILD_SHARED_LIBS)
    message(FATAL_ERROR "AnimGC: configure with -DBUILD_SHARED_LIBS=ON; a static plugin cannot be loaded.")
  endif ()
  include(GNUInstallDirs)
  set(CMAKE_INSTALL_LIBDIR "lib")
  paraview_plugin_scan(
    PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    PROVIDES_PLUGINS plugins
    ENABLE_BY_DEFAULT ON)
  paraview_plugin_build(
    RUNTIME_DESTINATION "bin"
    LIBRARY_DESTINATION "lib"
    LIBRARY_SUBDIRECTORY "paraview-plugins"
    PLUGINS ${plugins}
    AUTOLOAD ${plugins})
endif ()

if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()
