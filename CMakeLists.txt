cmake_minimum_required(VERSION 3.25)
project(deprit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DEPRIT_WERROR "Treat warnings as errors" OFF)
option(DEPRIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DEPRIT_BUILD_TESTS "Build the test suite" ON)
option(DEPRIT_BUILD_BENCH "Build the benchmarks" ON)
option(DEPRIT_FUZZ "Build the libFuzzer targets of the readers (clang; tests/fuzz)" OFF)
option(DEPRIT_PYTHON "Build the Python package (python/) when pybind11 and NumPy are found" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

# Everything comes from Debian's packages; nothing is downloaded at configure time.
find_package(GMP REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
# toml++ (libtomlplusplus-dev), header-only, for the model files; only src/io/model_file.cpp includes it.
find_path(TOMLPLUSPLUS_INCLUDE_DIR toml++/toml.h REQUIRED)

add_library(deprit_warnings INTERFACE)
target_compile_options(deprit_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${DEPRIT_WERROR}>:-Werror>)
if(DEPRIT_SANITIZE)
  target_compile_options(deprit_warnings INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(deprit_warnings INTERFACE -fsanitize=address,undefined)
endif()

add_library(deprit
  src/kernel/rational.cpp
  src/kernel/symbols.cpp
  src/kernel/series.cpp
  src/kernel/product.cpp
  src/kernel/parallel.cpp
  src/kernel/calculus.cpp
  src/kernel/substitute.cpp
  src/kernel/evaluate.cpp
  src/engine/homological.cpp
  src/engine/triangle.cpp
  src/engine/triangle_table.cpp
  src/engine/averaging.cpp
  src/engine/transformation.cpp
  src/emit/cpp.cpp
  src/io/text.cpp
  src/io/json.cpp
  src/io/latex.cpp
  src/io/circle_polynomial.cpp
  src/io/expression.cpp
  src/io/formula.cpp
  src/io/model_file.cpp
  src/io/output_file.cpp
  src/io/directory_lock.cpp
  src/io/input_file.cpp
  src/model/attitude.cpp
  src/model/theory.cpp
  src/model/gauge.cpp
  src/model/problem.cpp
  src/model/cases.cpp
  src/model/theory_document.cpp
  src/model/problem_document.cpp
  src/model/documents.cpp
  src/model/comparison.cpp
  src/model/rigid_body.cpp
  src/numerics/theory_layout.cpp
)
add_library(deprit::deprit ALIAS deprit)
# The built-in attitude model is models/attitude.toml: its bytes are compiled into the library.
include(EmbedText)
deprit_embed_text(${CMAKE_CURRENT_SOURCE_DIR}/models/attitude.toml ${CMAKE_CURRENT_BINARY_DIR}/generated/attitude_model.cpp
  deprit::attitude model_text deprit/model/attitude.hpp)
target_sources(deprit PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/attitude_model.cpp)
target_include_directories(deprit PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# The quad reference integration (src/model/comparison.cpp) is
# boost::multiprecision::float128, GCC's __float128, whose functions are in libquadmath.
target_link_libraries(deprit PUBLIC GMP::gmpxx Boost::headers quadmath PRIVATE $<BUILD_INTERFACE:deprit_warnings>)
target_link_libraries(deprit PUBLIC Eigen3::Eigen)
target_include_directories(deprit SYSTEM PRIVATE ${TOMLPLUSPLUS_INCLUDE_DIR})

add_executable(deprit_cli src/cli/main.cpp src/cli/arguments.cpp src/cli/model_commands.cpp
  src/model/cli/paper_commands.cpp src/model/cli/compare.cpp)
set_target_properties(deprit_cli PROPERTIES OUTPUT_NAME deprit)
target_link_libraries(deprit_cli PRIVATE deprit CLI11::CLI11 deprit_warnings)

# cmake --install: the library, its headers, the deprit tool, the order-4 module and a
# package configuration for find_package(deprit).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(DEPRIT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/deprit)
set(DEPRIT_INSTALL_THEORY4_DIR ${CMAKE_INSTALL_DATADIR}/deprit/codegen/order-4)
install(TARGETS deprit EXPORT deprit-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS deprit_cli EXPORT deprit-targets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/deprit DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY codegen/order-4/ DESTINATION ${DEPRIT_INSTALL_THEORY4_DIR})
install(EXPORT deprit-targets NAMESPACE deprit:: DESTINATION ${DEPRIT_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/deprit-config.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/deprit-config.cmake
  INSTALL_DESTINATION ${DEPRIT_INSTALL_CMAKEDIR} PATH_VARS DEPRIT_INSTALL_THEORY4_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/deprit-config-version.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/deprit-config.cmake ${CMAKE_CURRENT_BINARY_DIR}/deprit-config-version.cmake
  cmake/FindGMP.cmake DESTINATION ${DEPRIT_INSTALL_CMAKEDIR})

if(DEPRIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The Python package (docs/python.md), when pybind11 and NumPy are there. Debian's
# /usr/bin/python3 is the default interpreter: its dist-packages hold python3-numpy and
# pybind11, which a pyenv Python first on PATH does not see. -DPython3_EXECUTABLE=... picks another.
# Not under the sanitizers: an instrumented extension cannot be loaded by an uninstrumented python.
if(DEPRIT_PYTHON AND DEPRIT_SANITIZE)
  message(STATUS "deprit: not building the Python package under DEPRIT_SANITIZE")
elseif(DEPRIT_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter of the deprit package")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
  if(Python3_FOUND AND Python3_NumPy_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND)
    message(STATUS "deprit: building the Python package for ${Python3_EXECUTABLE} (pybind11 ${pybind11_VERSION})")
    add_subdirectory(python)
  else()
    message(STATUS "deprit: not building the Python package (needs pybind11 and Python 3 with NumPy)")
  endif()
endif()
if(DEPRIT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(DEPRIT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
