# libFuzzer targets, one per reader, under ASan and UBSan (clang only):
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 -DDEPRIT_FUZZ=ON
#   cmake --build build-fuzz --target fuzz_theory_json fuzz_number_table fuzz_model_file
# scripts/fuzz builds and runs them for a bounded time on the seed corpora beside this file.
# Only the readers and the kernel they build series with (and, for the model files, the
# engine the Problem links against) are compiled, instrumented.
set(DEPRIT_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_library(deprit_fuzz_io STATIC
  ${PROJECT_SOURCE_DIR}/src/io/json.cpp
  ${PROJECT_SOURCE_DIR}/src/io/input_file.cpp
  ${PROJECT_SOURCE_DIR}/src/io/output_file.cpp
  ${PROJECT_SOURCE_DIR}/src/kernel/rational.cpp
  ${PROJECT_SOURCE_DIR}/src/kernel/symbols.cpp
  ${PROJECT_SOURCE_DIR}/src/kernel/series.cpp
  ${PROJECT_SOURCE_DIR}/src/kernel/product.cpp
  ${PROJECT_SOURCE_DIR}/src/kernel/parallel.cpp
  ${PROJECT_SOURCE_DIR}/src/kernel/calculus.cpp
  ${PROJECT_SOURCE_DIR}/src/io/text.cpp
  ${PROJECT_SOURCE_DIR}/src/io/expression.cpp
  ${PROJECT_SOURCE_DIR}/src/io/formula.cpp
  ${PROJECT_SOURCE_DIR}/src/io/model_file.cpp
  ${PROJECT_SOURCE_DIR}/src/io/latex.cpp
  ${PROJECT_SOURCE_DIR}/src/io/circle_polynomial.cpp
  ${PROJECT_SOURCE_DIR}/src/model/problem_document.cpp
  ${PROJECT_SOURCE_DIR}/src/model/problem.cpp
  ${PROJECT_SOURCE_DIR}/src/engine/averaging.cpp
  ${PROJECT_SOURCE_DIR}/src/engine/homological.cpp
  ${PROJECT_SOURCE_DIR}/src/engine/transformation.cpp
  ${PROJECT_SOURCE_DIR}/src/engine/triangle.cpp
  ${PROJECT_SOURCE_DIR}/src/engine/triangle_table.cpp)
target_include_directories(deprit_fuzz_io PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_include_directories(deprit_fuzz_io SYSTEM PRIVATE ${TOMLPLUSPLUS_INCLUDE_DIR})
target_compile_options(deprit_fuzz_io PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
  -fno-omit-frame-pointer)
target_link_libraries(deprit_fuzz_io PUBLIC GMP::gmpxx Boost::headers)
foreach(reader theory_json number_table model_file)
  add_executable(fuzz_${reader} fuzz_${reader}.cpp)
  target_compile_options(fuzz_${reader} PRIVATE ${DEPRIT_FUZZ_FLAGS})
  target_link_options(fuzz_${reader} PRIVATE ${DEPRIT_FUZZ_FLAGS})
  target_link_libraries(fuzz_${reader} PRIVATE deprit_fuzz_io)
endforeach()
