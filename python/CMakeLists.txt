# python/: the Python module `fls3d` (docs/python.md): pybind11 bindings of
# the library (_fls3d) inside a package that adds the numpy-only pieces.
# Debian's interpreter, not one earlier on PATH (e.g. pyenv's): the module
# must match the Python whose numpy and pytest the tests use.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
      "Python for the fls3d module and its tests")
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

# The package in the build tree: PYTHONPATH=<build>/python.
set(FLS3D_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/fls3d)
# No link-time optimization: it would re-compile the module at every link.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
pybind11_add_module(fls3d_python MODULE
  arrays.cc
  bind_diagnose.cc
  bind_label_manifest.cc
  bind_motion.cc
  bind_options.cc
  bind_sequence.cc
  bind_solve.cc
  bind_sonar.cc
  module.cc
  # The CLI's flag bounds and error wording (no gflags in them), for the same
  # checks and messages.
  ${PROJECT_SOURCE_DIR}/apps/flag_bounds.cc
  ${PROJECT_SOURCE_DIR}/apps/flag_errors.cc
)
target_link_libraries(fls3d_python PRIVATE fls3d_label fls3d_writers fls3d_io
  fls3d_solver)
set_target_properties(fls3d_python PROPERTIES
  OUTPUT_NAME _fls3d
  LIBRARY_OUTPUT_DIRECTORY ${FLS3D_PYTHON_PACKAGE_DIR})
set(FLS3D_PYTHON_SOURCES __init__.py label_dataset.py)
foreach(file IN LISTS FLS3D_PYTHON_SOURCES)
  configure_file(fls3d/${file} ${FLS3D_PYTHON_PACKAGE_DIR}/${file} COPYONLY)
endforeach()

# Installed into the interpreter's site-packages layout under the prefix:
# lib/python3.11/dist-packages on Debian (so /usr/local is on sys.path),
# lib/python3.X/site-packages elsewhere.
if(NOT DEFINED FLS3D_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
      "import sysconfig; p = sysconfig.get_path('platlib'); print(p[p.index('/lib/') + 1:])"
    OUTPUT_VARIABLE fls3d_python_dir OUTPUT_STRIP_TRAILING_WHITESPACE
    RESULT_VARIABLE fls3d_python_rc)
  if(NOT fls3d_python_rc EQUAL 0 OR fls3d_python_dir STREQUAL "")
    set(fls3d_python_dir
        lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
  endif()
  set(FLS3D_PYTHON_INSTALL_DIR ${fls3d_python_dir} CACHE STRING
      "Where cmake --install puts the fls3d package, relative to the prefix")
endif()
if(FLS3D_INSTALL)
  install(TARGETS fls3d_python
          LIBRARY DESTINATION ${FLS3D_PYTHON_INSTALL_DIR}/fls3d
          COMPONENT fls3d_python)
  foreach(file IN LISTS FLS3D_PYTHON_SOURCES)
    install(FILES fls3d/${file} DESTINATION ${FLS3D_PYTHON_INSTALL_DIR}/fls3d
            COMPONENT fls3d_python)
  endforeach()
endif()

if(BUILD_TESTING)
  # One CTest test per pytest file (they run in parallel), with the built
  # package first on the path and the fls3d command for comparisons.
  foreach(test_file solve_test sonar_test sequence_test label_dataset_test
                    motion_test)
    add_test(NAME python_${test_file}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/tests/${test_file}.py)
    set_tests_properties(python_${test_file} PROPERTIES
      LABELS python
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;FLS3D_BINARY=$<TARGET_FILE:fls3d>;FLS3D_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endif()
