# deprit compare over 30 periods of test1 at order 6 with the default (extended) reference:
# its own error bound in μ must stay at 10⁻¹² rad or below, under the order-6 theory's error
# (below 10⁻⁹ rad), and the run under 60 s (the test's TIMEOUT). -DDEPRIT=... -DWORK=dir
file(REMOVE_RECURSE "${WORK}")
execute_process(COMMAND "${DEPRIT}" --quiet compare --case test1 --order 6 --periods 30 --gm 398600.4418 --out "${WORK}"
  RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "deprit compare failed (${rc})")
endif()
file(READ "${WORK}/summary.json" summary)
string(JSON type GET "${summary}" reference type)
string(JSON bound GET "${summary}" reference error_bound mu)
string(JSON theory GET "${summary}" full max_abs_mu)
string(JSON ratio GET "${summary}" full_over_reference_bound mu)
message(STATUS "reference ${type}: error bound in mu ${bound} rad; full theory ${theory} rad; ratio ${ratio}")
if(NOT type STREQUAL "extended")
  message(FATAL_ERROR "the default reference is ${type}, not extended")
endif()
# CMake compares numbers as doubles, exponents included ("2.5e-14" LESS "1e-12").
if(NOT bound LESS_EQUAL 1e-12 OR NOT bound GREATER 0)
  message(FATAL_ERROR "reference error bound in mu ${bound} rad is not in (0, 1e-12]")
endif()
if(NOT theory LESS 1e-9)
  message(FATAL_ERROR "the order-6 theory's error in mu ${theory} rad is not below 1e-9")
endif()
if(NOT ratio GREATER 100)
  message(FATAL_ERROR "the theory's error is only ${ratio} times the reference's bound")
endif()
