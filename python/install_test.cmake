# cmake --install of the build into a scratch prefix, then the package imported from there
# (not from the build tree) finds its models in PREFIX/share/deprit/models and generates.
# Usage: cmake -DBUILD=... -DPREFIX=... -DDIR=<package dir under the prefix> -DPYTHON=... -P install_test.cmake
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${PREFIX} RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install ${BUILD} --prefix ${PREFIX} failed")
endif()
set(check [=[
import os, sys, deprit
prefix = os.path.realpath(sys.argv[1])
assert os.path.realpath(deprit.__file__).startswith(prefix + os.sep), deprit.__file__
models = os.path.realpath(deprit.models.directory())
assert models == os.path.join(prefix, "share", "deprit", "models"), models
theory = deprit.generate(deprit.models.duffing(), 2, progress=False)
assert theory.order == 2 and "K1_2" in theory
print("installed package:", deprit.__file__)
]=])
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=DEPRIT_MODELS_DIR PYTHONPATH=${PREFIX}/${DIR}
                        ${PYTHON} -c "${check}" ${PREFIX}
                WORKING_DIRECTORY ${PREFIX} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed package does not work")
endif()
