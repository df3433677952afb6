find_package(benchmark REQUIRED)
foreach(b bench_kernel bench_theory bench_calibration)
  add_executable(${b} ${b}.cpp)
  target_link_libraries(${b} PRIVATE deprit benchmark::benchmark deprit_warnings)
endforeach()

# bench_propagation: the analytical propagator against numerical integration, side by side.
# Two emitted modules: the checked-in order-4 one (codegen/order-4, namespace deprit_theory)
# and an order-8 one emitted at build time from series/order-8/theory.json under namespace
# deprit_theory8 and header theory8.hpp (bench/emit_module.cpp), 8 units.
file(GLOB DEPRIT_BENCH_THEORY4_SOURCES ${PROJECT_SOURCE_DIR}/codegen/order-4/*.cpp)
add_library(deprit_bench_theory4 STATIC ${DEPRIT_BENCH_THEORY4_SOURCES})
target_include_directories(deprit_bench_theory4 PUBLIC ${PROJECT_SOURCE_DIR}/codegen/order-4)
target_link_libraries(deprit_bench_theory4 PRIVATE deprit_warnings)

add_executable(deprit_emit_module emit_module.cpp)
target_link_libraries(deprit_emit_module PRIVATE deprit deprit_warnings)
set(DEPRIT_THEORY8_DIR ${CMAKE_CURRENT_BINARY_DIR}/order-8)
set(DEPRIT_THEORY8_FILES theory8.hpp tables_common.cpp tables_0.cpp tables_1.cpp tables_2.cpp tables_3.cpp
  tables_4.cpp tables_5.cpp tables_6.cpp tables_7.cpp)
list(TRANSFORM DEPRIT_THEORY8_FILES PREPEND ${DEPRIT_THEORY8_DIR}/ OUTPUT_VARIABLE DEPRIT_THEORY8_OUTPUTS)
add_custom_command(OUTPUT ${DEPRIT_THEORY8_OUTPUTS}
  COMMAND deprit_emit_module ${PROJECT_SOURCE_DIR}/series/order-8/theory.json ${DEPRIT_THEORY8_DIR} deprit_theory8 theory8.hpp 8
  DEPENDS deprit_emit_module ${PROJECT_SOURCE_DIR}/series/order-8/theory.json
  COMMENT "Emitting the order-8 C++ module for bench_propagation")
set(DEPRIT_THEORY8_SOURCES ${DEPRIT_THEORY8_OUTPUTS})
list(FILTER DEPRIT_THEORY8_SOURCES INCLUDE REGEX "\\.cpp$")
add_library(deprit_bench_theory8 STATIC ${DEPRIT_THEORY8_SOURCES})
target_include_directories(deprit_bench_theory8 PUBLIC ${DEPRIT_THEORY8_DIR})
target_link_libraries(deprit_bench_theory8 PRIVATE deprit_warnings)

add_executable(bench_propagation bench_propagation.cpp)
target_compile_definitions(bench_propagation PRIVATE
  DEPRIT_ORDER4_JSON="${PROJECT_SOURCE_DIR}/series/order-4/theory.json"
  DEPRIT_ORDER8_JSON="${PROJECT_SOURCE_DIR}/series/order-8/theory.json")
target_link_libraries(bench_propagation PRIVATE deprit deprit_bench_theory4 deprit_bench_theory8 benchmark::benchmark
  deprit_warnings)

# bench_generic_propagation: in C++, what the Python package runs (python/src/module.cpp), for
# the ratios python/bench_propagator.py prints; the emitted modules above for context.
add_executable(bench_generic_propagation bench_generic_propagation.cpp)
target_compile_definitions(bench_generic_propagation PRIVATE
  DEPRIT_ATTITUDE_MODEL="${PROJECT_SOURCE_DIR}/models/attitude.toml")
target_link_libraries(bench_generic_propagation PRIVATE deprit deprit_bench_theory4 deprit_bench_theory8
  benchmark::benchmark deprit_warnings)
