# The Python package `deprit` (docs/python.md): the extension module deprit._deprit (pybind11)
# and the pure-Python files of python/deprit, gathered in ${CMAKE_BINARY_DIR}/python/deprit so
# that PYTHONPATH=build/python imports it from the build tree.
set(DEPRIT_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/deprit)

pybind11_add_module(deprit_python MODULE src/module.cpp)
set_target_properties(deprit_python PROPERTIES OUTPUT_NAME _deprit LIBRARY_OUTPUT_DIRECTORY ${DEPRIT_PYTHON_DIR})
target_link_libraries(deprit_python PRIVATE deprit deprit_warnings)
target_include_directories(deprit_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
# The library is linked into a shared object.
set_target_properties(deprit PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Where the package is installed, relative to the prefix: the interpreter's own site
# directory when it lies under CMAKE_INSTALL_PREFIX (Debian's python3 and the default
# /usr/local: lib/python3.X/dist-packages, which it searches), else the platlib of the
# posix_prefix scheme (lib/python3.X/site-packages).
if(NOT DEFINED DEPRIT_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c [=[
import os, sys, sysconfig
prefix = os.path.realpath(sys.argv[1])
site = os.path.realpath(sysconfig.get_path('platlib'))
if os.path.commonpath([prefix, site]) == prefix and site != prefix:
    print(os.path.relpath(site, prefix))
else:
    print(os.path.relpath(sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': '/', 'base': '/'}), '/'))
]=] ${CMAKE_INSTALL_PREFIX}
    OUTPUT_VARIABLE default_dir OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(DEPRIT_PYTHON_INSTALL_DIR ${default_dir} CACHE STRING "Where cmake --install puts the Python package (relative to the prefix, or absolute)")
endif()
set(DEPRIT_INSTALL_MODELS_DIR ${CMAKE_INSTALL_DATADIR}/deprit/models)
if(IS_ABSOLUTE ${DEPRIT_PYTHON_INSTALL_DIR})
  set(installed_package ${DEPRIT_PYTHON_INSTALL_DIR}/deprit)
else()
  set(installed_package ${CMAKE_INSTALL_PREFIX}/${DEPRIT_PYTHON_INSTALL_DIR}/deprit)
endif()
file(RELATIVE_PATH DEPRIT_MODELS_RELATIVE ${installed_package} ${CMAKE_INSTALL_PREFIX}/${DEPRIT_INSTALL_MODELS_DIR})
set(DEPRIT_SOURCE_MODELS ${PROJECT_SOURCE_DIR}/models)
configure_file(deprit/_paths.py.in ${DEPRIT_PYTHON_DIR}/_paths.py @ONLY)

file(GLOB package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/deprit/*.py)
foreach(f IN LISTS package_files)
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${DEPRIT_PYTHON_DIR}/${name} COPYONLY)
endforeach()

install(TARGETS deprit_python LIBRARY DESTINATION ${DEPRIT_PYTHON_INSTALL_DIR}/deprit)
install(FILES ${package_files} ${DEPRIT_PYTHON_DIR}/_paths.py DESTINATION ${DEPRIT_PYTHON_INSTALL_DIR}/deprit)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/ DESTINATION ${DEPRIT_INSTALL_MODELS_DIR} FILES_MATCHING PATTERN "*.toml")

if(DEPRIT_BUILD_TESTS)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t IN LISTS python_tests)
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python.${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python.${name} PROPERTIES LABELS python
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;DEPRIT_CLI=$<TARGET_FILE:deprit_cli>;DEPRIT_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
  endforeach()
  # The installed package, imported away from the build tree.
  if(NOT IS_ABSOLUTE ${DEPRIT_PYTHON_INSTALL_DIR})
    add_test(NAME python.install COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR}
      -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install-test -DDIR=${DEPRIT_PYTHON_INSTALL_DIR}
      -DPYTHON=${Python3_EXECUTABLE} -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
    set_tests_properties(python.install PROPERTIES LABELS python)
  endif()
endif()
