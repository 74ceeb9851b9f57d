# pvpython tests: the built plugin loaded the way users load it.
set(launcher "${CMAKE_BINARY_DIR}/bin/animgc-pvpython")
set(shared_data "${PROJECT_SOURCE_DIR}/../shared/data")
foreach (name IN ITEMS test_plugin_loads test_sample_roundtrip test_unstructured_roundtrip test_distortion_reference test_distortion_invariance test_distortion_inputs test_correlation_thesis
                       test_bad_input test_cow_roundtrip test_rate_control_cow test_segmentation test_composite_input test_svd_levels test_client_server test_nothing_lost test_cli test_python_api test_mpi_pieces test_mpi_writer test_mpi_distortion test_mpi_segmentation test_array_bounds test_static_mesh test_real_inputs test_windows test_insitu)
  add_test(NAME Python.${name}
    COMMAND "${launcher}" "${CMAKE_CURRENT_SOURCE_DIR}/${name}.py")
  set_tests_properties(Python.${name} PROPERTIES
    SKIP_RETURN_CODE 77
    TIMEOUT 600
    ENVIRONMENT "ANIMGC_TEST_WORKDIR=${CMAKE_CURRENT_BINARY_DIR}/${name};ANIMGC_SHARED_DATA=${shared_data};ANIMGC_LAUNCHER=${launcher}")
endforeach ()

# README command 1 stays true: the demo runs and writes its picture.
find_program(XVFB Xvfb)
if (XVFB)
  add_test(NAME Demo.runs
    COMMAND bash "${PROJECT_SOURCE_DIR}/scripts/with-xvfb.sh"
            "${launcher}" "${CMAKE_CURRENT_SOURCE_DIR}/check_demo.py" "${PROJECT_SOURCE_DIR}/scripts/demo.py"
            "${CMAKE_CURRENT_BINARY_DIR}/demo")
  # One Xvfb at a time: two servers started together can pick the same
  # display and break each other's connections (Tutorial.pictures lost its
  # X connection while Demo.runs started its server, under ctest -j2).
  set_tests_properties(Demo.runs PROPERTIES TIMEOUT 600 RESOURCE_LOCK xvfb
    ENVIRONMENT "ANIMGC_LAUNCHER=${launcher}")
  # The tutorial's screenshots are made by a script that keeps working.
  add_test(NAME Tutorial.pictures
    COMMAND bash "${PROJECT_SOURCE_DIR}/scripts/with-xvfb.sh"
            "${launcher}" "${CMAKE_CURRENT_SOURCE_DIR}/check_tutorial.py" "${PROJECT_SOURCE_DIR}/docs/make_tutorial.py"
            "${CMAKE_CURRENT_BINARY_DIR}/tutorial")
  set_tests_properties(Tutorial.pictures PROPERTIES TIMEOUT 600 RESOURCE_LOCK xvfb
    ENVIRONMENT "ANIMGC_LAUNCHER=${launcher}")
endif ()
