find_package(GTest REQUIRED)
include(GoogleTest)

# One test file per source unit.
set(DEPRIT_TESTS
  test_rational test_key test_parallel test_series test_product test_calculus test_evaluate test_substitute
  test_text test_latex test_circle_polynomial test_theory_document test_json test_output_file test_input_file
  test_directory_lock test_attitude test_homological test_gauge test_triangle test_averaging test_transformation test_theory
  test_expression test_formula test_problem test_model_file test_models)
list(APPEND DEPRIT_TESTS test_rigid_body test_cases)
list(APPEND DEPRIT_TESTS test_problem_document test_documents test_problem_coordinates)
foreach(t IN LISTS DEPRIT_TESTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.cpp)
    add_executable(${t} ${t}.cpp)
    target_link_libraries(${t} PRIVATE deprit GTest::gtest_main deprit_warnings)
    target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
    gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# Nothing above the engine but the attitude model itself names the attitude model's symbols.
add_test(NAME generic_names COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/generic_names.sh ${PROJECT_SOURCE_DIR})

# The command line's model path, run as a user runs it.
add_executable(test_model_commands test_model_commands.cpp)
target_link_libraries(test_model_commands PRIVATE GTest::gtest_main deprit_warnings)
target_compile_definitions(test_model_commands PRIVATE DEPRIT_CLI="$<TARGET_FILE:deprit_cli>"
                                                       DEPRIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_model_commands deprit_cli)
gtest_discover_tests(test_model_commands DISCOVERY_TIMEOUT 60)

# The checked-in theories must be exactly what the program computes, and the same bytes
# from the model file models/attitude.toml.
foreach(order 4 8)
  set(cpp_check)
  if(order EQUAL 4)
    set(cpp_check -DEXPECTED_CPP=${PROJECT_SOURCE_DIR}/codegen/order-4
      -DEXPECTED_TEX=${PROJECT_SOURCE_DIR}/series/order-4/theory.tex)
  endif()
  add_test(NAME generate_order${order}_reproducible
    COMMAND ${CMAKE_COMMAND} -DDEPRIT=$<TARGET_FILE:deprit_cli> -DORDER=${order}
      -DEXPECTED=${PROJECT_SOURCE_DIR}/series/order-${order}/theory.json
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/generate-order-${order} ${cpp_check}
      -DMODEL=${PROJECT_SOURCE_DIR}/models/attitude.toml
      -P ${CMAKE_CURRENT_SOURCE_DIR}/generate_reproducible.cmake)
endforeach()

# The emitted order-4 module, twice: the checked-in copy, and one generated now by the
# just-built deprit (so a change to the engine that changes the emitted code is noticed by
# the reproducibility test above and compiled here).
set(DEPRIT_FRESH ${CMAKE_CURRENT_BINARY_DIR}/fresh-order-4)
set(DEPRIT_FRESH_FILES theory.hpp tables_common.cpp tables_0.cpp tables_1.cpp tables_2.cpp tables_3.cpp)
list(TRANSFORM DEPRIT_FRESH_FILES PREPEND ${DEPRIT_FRESH}/cpp/ OUTPUT_VARIABLE DEPRIT_FRESH_OUTPUTS)
add_custom_command(OUTPUT ${DEPRIT_FRESH_OUTPUTS} ${DEPRIT_FRESH}/theory.json
  COMMAND deprit_cli --quiet generate --order 4 --out ${DEPRIT_FRESH}
  DEPENDS deprit_cli
  COMMENT "Generating the order-4 theory and its C++ module with the just-built deprit")
foreach(copy checked fresh)
  if(copy STREQUAL "checked")
    file(GLOB sources ${PROJECT_SOURCE_DIR}/codegen/order-4/*.cpp)
    set(include_dir ${PROJECT_SOURCE_DIR}/codegen/order-4)
    set(json ${PROJECT_SOURCE_DIR}/series/order-4/theory.json)
  else()
    set(sources ${DEPRIT_FRESH_OUTPUTS})
    list(FILTER sources INCLUDE REGEX "\\.cpp$")
    set(include_dir ${DEPRIT_FRESH}/cpp)
    set(json ${DEPRIT_FRESH}/theory.json)
  endif()
  add_library(deprit_theory4_${copy} STATIC ${sources})
  target_include_directories(deprit_theory4_${copy} PUBLIC ${include_dir})
  target_link_libraries(deprit_theory4_${copy} PRIVATE deprit_warnings)
  add_executable(test_codegen_${copy} test_codegen.cpp)
  target_compile_definitions(test_codegen_${copy} PRIVATE DEPRIT_THEORY_JSON="${json}")
  target_link_libraries(test_codegen_${copy} PRIVATE deprit deprit_theory4_${copy} GTest::gtest_main deprit_warnings)
  gtest_discover_tests(test_codegen_${copy} TEST_PREFIX ${copy}. DISCOVERY_TIMEOUT 60)
endforeach()

foreach(t test_latex test_theory_document)
  target_compile_definitions(${t} PRIVATE DEPRIT_THEORY_JSON="${PROJECT_SOURCE_DIR}/series/order-4/theory.json")
endforeach()
target_compile_definitions(test_models PRIVATE DEPRIT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
foreach(t test_attitude test_problem_document test_documents)
  target_compile_definitions(${t} PRIVATE DEPRIT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
endforeach()
target_compile_definitions(test_documents PRIVATE DEPRIT_THEORY_JSON="${PROJECT_SOURCE_DIR}/series/order-4/theory.json")
# The embedded model's generator (cmake/EmbedText.cmake): the exact bytes, and a refused
# configure for a text that holds its delimiter or a carriage return.
add_test(NAME embed_text COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR}
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/embed-text -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake)

add_executable(test_propagator test_propagator.cpp)
target_compile_definitions(test_propagator PRIVATE DEPRIT_THEORY_JSON="${PROJECT_SOURCE_DIR}/series/order-4/theory.json")
target_link_libraries(test_propagator PRIVATE deprit deprit_theory4_checked GTest::gtest_main deprit_warnings)
gtest_discover_tests(test_propagator DISCOVERY_TIMEOUT 60)

# The generic propagator on a problem of one pair (models/duffing.toml), against RK4.
add_executable(test_generic_propagator test_generic_propagator.cpp)
target_compile_definitions(test_generic_propagator PRIVATE DEPRIT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
target_link_libraries(test_generic_propagator PRIVATE deprit GTest::gtest_main deprit_warnings)
gtest_discover_tests(test_generic_propagator DISCOVERY_TIMEOUT 60)

# The command line: bad input gets exit status 2 and one line naming the problem. Each test
# writes into a directory of its own: tests run in parallel, and an output directory has one
# writer at a time (a shared one made them fail by turns with "another deprit is writing").
function(deprit_cli_error name expect)
  add_test(NAME cli_error_${name}
    COMMAND ${CMAKE_COMMAND} -DDEPRIT=$<TARGET_FILE:deprit_cli> "-DARGS=${ARGN}" "-DEXPECT=${expect}"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect_error.cmake)
endfunction()
deprit_cli_error(order_zero "order" generate --order 0 --out ${CMAKE_CURRENT_BINARY_DIR}/bad-order_zero)
deprit_cli_error(order_negative "order" generate --order -3 --out ${CMAKE_CURRENT_BINARY_DIR}/bad-order_negative)
deprit_cli_error(order_not_integer "order" generate --order 2.5 --out ${CMAKE_CURRENT_BINARY_DIR}/bad-order_not_integer)
deprit_cli_error(order_too_high "order" generate --order 31 --out ${CMAKE_CURRENT_BINARY_DIR}/bad-order_too_high)
deprit_cli_error(unknown_case "case" mean --case test3)
deprit_cli_error(unknown_gauge "gauge" mean --case test1 --gauge average)
add_test(NAME cli_generate_gauge_paper COMMAND ${CMAKE_COMMAND} -DDEPRIT=$<TARGET_FILE:deprit_cli>
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/generate-gauge -P ${CMAKE_CURRENT_SOURCE_DIR}/generate_gauge.cmake)
deprit_cli_error(bad_gm "gm" mean --case test1 --gm -1)
deprit_cli_error(unknown_subcommand "" frobnicate)
add_test(NAME cli_mean_json COMMAND deprit_cli mean --case test1 --json)
set_tests_properties(cli_mean_json PROPERTIES PASS_REGULAR_EXPRESSION
  "\"ell\": [-0-9.e]+, \"mu\": [-0-9.e]+, \"nu\": [-0-9.e]+, \"L\": [-0-9.e]+, \"M\": [-0-9.e]+, \"N\": [-0-9.e]+,.*\"params\": \\{\"a1\"")

# The paper's set-up by default (docs/units.md): the gauge, GM and spin of the printed states.
add_test(NAME cli_mean_paper_setup COMMAND deprit_cli --quiet mean --case test2 --json)
set_tests_properties(cli_mean_paper_setup PROPERTIES PASS_REGULAR_EXPRESSION
  "\"gauge\": \"paper\", \"method\": \"newton\", \"gm\": 398600.4415, \"spin\": \"axial\",.*\"mu\": 0\\.000305778907")

add_executable(test_integrator test_integrator.cpp)
target_link_libraries(test_integrator PRIVATE deprit deprit_theory4_checked GTest::gtest_main deprit_warnings)
# The quad integrations over a whole orbit take half a minute: label slow (the sanitizer
# build runs ctest -LE slow).
gtest_discover_tests(test_integrator DISCOVERY_TIMEOUT 60 TEST_FILTER "-*Slow.*")
gtest_discover_tests(test_integrator DISCOVERY_TIMEOUT 60 TEST_FILTER "*Slow.*" PROPERTIES LABELS slow)

# deprit compare writes the CSVs, the summary (and the plots where gnuplot is installed).
set(DEPRIT_PLOTS)
find_program(GNUPLOT gnuplot)
if(GNUPLOT)
  set(DEPRIT_PLOTS errors_secular.png errors_full.png torque_free.png)
endif()
add_test(NAME cli_compare_outputs COMMAND ${CMAKE_COMMAND} -DDEPRIT=$<TARGET_FILE:deprit_cli>
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/compare "-DARGS=--case;test1;--order;4;--periods;0.2;--samples;200"
  "-DFILES=errors_secular.csv;errors_full.csv;numerical.csv;torque_free.csv;summary.txt;summary.json;${DEPRIT_PLOTS}"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_outputs.cmake)
add_test(NAME cli_compare_orders COMMAND ${CMAKE_COMMAND} -DDEPRIT=$<TARGET_FILE:deprit_cli>
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/compare-orders "-DARGS=--case;test2;--orders;2..4;--periods;0.2;--samples;50"
  "-DFILES=orders.csv;orders.txt" -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_outputs.cmake)
deprit_cli_error(bad_orders "orders" compare --case test1 --orders 5..2 --out ${CMAKE_CURRENT_BINARY_DIR}/bad-bad_orders)
deprit_cli_error(bad_reference "reference" compare --case test1 --reference single
  --out ${CMAKE_CURRENT_BINARY_DIR}/bad-bad_reference)
# The quad reference, its error bound, and the double integration against it.
add_test(NAME cli_compare_reference_quad COMMAND deprit_cli --quiet compare --case test1 --order 2 --periods 0.02
  --samples 20 --reference quad --out ${CMAKE_CURRENT_BINARY_DIR}/compare-quad)
set_tests_properties(cli_compare_reference_quad PROPERTIES PASS_REGULAR_EXPRESSION
  "reference integration: quad \\(float128\\), tolerance 1e-20.*error bound \\(max \\|reference - check\\|\\): mu [0-9]\\.[0-9]+e-(1[6-9]|2[0-9]).*double - reference")
# The default (extended) reference over 30 periods of test1: its error bound in μ at most
# 10⁻¹² rad, the order-6 theory's error below 10⁻⁹, within 60 s. Slow: the sanitizer build
# skips it.
add_test(NAME cli_compare_reference_30_periods COMMAND ${CMAKE_COMMAND} -DDEPRIT=$<TARGET_FILE:deprit_cli>
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/compare-30 -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_reference_30.cmake)
set_tests_properties(cli_compare_reference_30_periods PROPERTIES LABELS slow TIMEOUT 60)
deprit_cli_error(show_unknown_series "no series" show no_such_series --theory ${PROJECT_SOURCE_DIR}/series/order-4/theory.json)
deprit_cli_error(show_missing_file "cannot" show n_mu --theory ${CMAKE_CURRENT_BINARY_DIR}/no-such-file.json)
deprit_cli_error(show_malformed_file "malformed.json:2:" show n_mu --theory ${CMAKE_CURRENT_SOURCE_DIR}/data/malformed.json)
deprit_cli_error(propagate_bad_state "state" propagate --state 1,2,3 --params 1,2,3,4)
deprit_cli_error(propagate_singular "sin J" propagate --state 1,0,0,0.5,1,1 --params 0.1,0.07,0.0004,-3e-7)
add_test(NAME cli_propagate_csv COMMAND deprit_cli --quiet propagate --case test2 --periods 0.1 --steps 2)
set_tests_properties(cli_propagate_csv PROPERTIES PASS_REGULAR_EXPRESSION
  "^t,ell,mu,nu,L,M,N,lambda\n0,[^\n]*\n[0-9.e+-]+,[^\n]*\n[0-9.e+-]+,[^\n]*\n$")
add_test(NAME cli_propagate_input_file COMMAND deprit_cli --quiet propagate --input ${CMAKE_CURRENT_SOURCE_DIR}/data/propagate_input.json
  --periods 1 --steps 2)
set_tests_properties(cli_propagate_input_file PROPERTIES PASS_REGULAR_EXPRESSION
  "^t,ell,mu,nu,L,M,N,lambda\n0,0.1,[^\n]*,0.5,[^\n]*\n[0-9.e+-]+,[^\n]*\n[0-9.e+-]+,[^\n]*\n$")
deprit_cli_error(propagate_input_bad_number "propagate_input_bad_number.json:2:32: expected a number" propagate
  --input ${CMAKE_CURRENT_SOURCE_DIR}/data/propagate_input_bad_number.json)
deprit_cli_error(propagate_input_missing "lacks \"M\"" propagate --input ${CMAKE_CURRENT_SOURCE_DIR}/data/propagate_input_missing.json)
deprit_cli_error(propagate_input_no_file "cannot open" propagate --input ${CMAKE_CURRENT_BINARY_DIR}/no-such-input.json)
add_test(NAME cli_show_latex COMMAND deprit_cli show K2_2 --theory ${PROJECT_SOURCE_DIR}/series/order-4/theory.json --format latex)
set_tests_properties(cli_show_latex PROPERTIES PASS_REGULAR_EXPRESSION "\\\\kappa")

# The whole order-4 theory as a LaTeX document, compiled by pdflatex without errors or
# overfull boxes (--strict) where pdflatex is installed.
find_program(PDFLATEX pdflatex)
if(PDFLATEX)
  add_test(NAME latex_document_compiles COMMAND deprit_cli --quiet latex --strict
    --theory ${PROJECT_SOURCE_DIR}/series/order-4/theory.json --out ${CMAKE_CURRENT_BINARY_DIR}/latex/theory.tex)
else()
  add_test(NAME latex_document_compiles COMMAND ${CMAKE_COMMAND} -E echo
    "skipped: pdflatex is not installed (Debian: texlive-latex-base texlive-latex-extra)")
  set_tests_properties(latex_document_compiles PROPERTIES SKIP_REGULAR_EXPRESSION "skipped")
endif()
deprit_cli_error(latex_not_a_theory "not a deprit attitude theory" latex --no-pdf
  --theory ${CMAKE_CURRENT_SOURCE_DIR}/data/not_a_theory.json --out ${CMAKE_CURRENT_BINARY_DIR}/bad-latex_not_a_theory/x.tex)

# Output safety, bounded input, names and messages (docs/reliability.md): one test per case
# of tests/cli_output_safety.sh, with fault injection by /dev/full, ulimit -f and strace.
set(DEPRIT_SAFETY_CASES
  stdout_full_show stdout_full_hamiltonian stdout_full_mean stdout_full_propagate propagate_out_full
  propagate_out_fsize propagate_out_kill generate_fsize generate_kill generate_cpp_out_foreign latex_fsize
  one_writer_generate one_writer_compare one_writer_bad_arguments theory_dev_zero theory_directory theory_too_large times_bad input_checked
  periods_nan periods_overflow domain latex_injection long_numbers unknown_subcommand)
foreach(c IN LISTS DEPRIT_SAFETY_CASES)
  add_test(NAME cli_safety_${c} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_output_safety.sh $<TARGET_FILE:deprit_cli>
    ${c} ${CMAKE_CURRENT_BINARY_DIR}/safety/${c} ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_safety_${c} PROPERTIES SKIP_REGULAR_EXPRESSION "skipped:")
endforeach()

# Every example of every subcommand's --help works when pasted.
add_test(NAME cli_help_examples COMMAND ${CMAKE_COMMAND} -DDEPRIT=$<TARGET_FILE:deprit_cli>
  -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/help-examples
  -P ${CMAKE_CURRENT_SOURCE_DIR}/help_examples.cmake)
set_tests_properties(cli_help_examples PROPERTIES LABELS slow)

# The user program of docs/examples, against the checked-in emitted module.
add_executable(example_propagate_test1 ${PROJECT_SOURCE_DIR}/docs/examples/propagate_test1.cpp)
target_link_libraries(example_propagate_test1 PRIVATE deprit deprit_theory4_checked deprit_warnings)
add_test(NAME example_propagate_test1 COMMAND example_propagate_test1)
set_tests_properties(example_propagate_test1 PROPERTIES PASS_REGULAR_EXPRESSION "frequencies \\(rad/s\\): n_mu = 1\\.57")
# The same program as a user builds it: against a temporary install prefix, with
# find_package(deprit) (docs/examples/CMakeLists.txt). Not in the sanitizer build, whose
# library needs the sanitizer runtime.
add_test(NAME install_and_link_example COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR}
  -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install-example
  -P ${CMAKE_CURRENT_SOURCE_DIR}/install_example.cmake)
set_tests_properties(install_and_link_example PROPERTIES LABELS slow)
