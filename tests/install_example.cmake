# Installs the just-built deprit into a temporary prefix, then configures, builds and runs
# the user program of docs/examples against it: -DBUILD=… -DSOURCE=… -DWORK=…
file(REMOVE_RECURSE "${WORK}")
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(output "${out}" PARENT_SCOPE)
endfunction()
run(${CMAKE_COMMAND} --install "${BUILD}" --prefix "${WORK}/prefix")
foreach(f bin/deprit include/deprit/numerics/propagator.hpp lib/cmake/deprit/deprit-config.cmake
          share/deprit/codegen/order-4/theory.hpp)
  if(NOT EXISTS "${WORK}/prefix/${f}")
    message(FATAL_ERROR "cmake --install did not install ${f}")
  endif()
endforeach()
# A module emitted from a model file, compiled by the installed deprit_add_theory().
run("${WORK}/prefix/bin/deprit" --quiet generate --model "${SOURCE}/models/pendulum.toml" --order 12 --out "${WORK}/pendulum")
run(${CMAKE_COMMAND} -S "${SOURCE}/docs/examples" -B "${WORK}/build" -DCMAKE_BUILD_TYPE=Release
    "-DCMAKE_PREFIX_PATH=${WORK}/prefix" "-DDEPRIT_MODEL_THEORY_DIR=${WORK}/pendulum/cpp")
run(${CMAKE_COMMAND} --build "${WORK}/build" -j 2)
run("${WORK}/build/propagate_test1")
message("${output}")
if(NOT output MATCHES "frequencies \\(rad/s\\): n_mu = 1\\.57")
  message(FATAL_ERROR "unexpected output of the installed example")
endif()
# The compiled pendulum module against the interpreted series of the same theory.
execute_process(COMMAND "${WORK}/build/propagate_model" "${SOURCE}/models/pendulum.toml" "${WORK}/pendulum/theory.json"
                        200 20 theta=1.5707963267948966 J=0.08
                RESULT_VARIABLE rc OUTPUT_VARIABLE rows ERROR_VARIABLE difference)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "propagate_model failed (${rc}): ${difference}")
endif()
message("${rows}${difference}")
if(NOT rows MATCHES "^t,theta,J\n0,1.5707963267948966,0\\.0(80000000000000|79999999999999)[0-9]*\n.*\n200,[^\n]*\n$")
  message(FATAL_ERROR "unexpected output of propagate_model")
endif()
if(NOT difference MATCHES "difference between the compiled and the interpreted theory: (0|[0-9.]+e-(1[2-9]|[2-9][0-9]))\n$")
  message(FATAL_ERROR "the compiled and the interpreted pendulum differ: ${difference}")
endif()
