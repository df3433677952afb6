# A user's project: links the deprit library and an emitted propagation module found
# through an install prefix.
#
#   cmake --install build --prefix $HOME/deprit
#   cmake -S docs/examples -B example-build -DCMAKE_PREFIX_PATH=$HOME/deprit
#   cmake --build example-build && example-build/propagate_test1
#
# -DDEPRIT_THEORY_DIR=order-6/cpp compiles a module you generated instead of the
# installed order-4 one.
cmake_minimum_required(VERSION 3.25)
project(deprit_example LANGUAGES CXX)

find_package(deprit 0.1 REQUIRED)
set(DEPRIT_THEORY_DIR "${deprit_THEORY4_DIR}" CACHE PATH "A module emitted by deprit generate (its cpp/ directory)")
deprit_add_theory(theory "${DEPRIT_THEORY_DIR}")

add_executable(propagate_test1 propagate_test1.cpp)
target_link_libraries(propagate_test1 PRIVATE deprit::deprit theory)

# -DDEPRIT_MODEL_THEORY_DIR=DIR/cpp, a module emitted from a model file
# (deprit generate --model FILE --out DIR), also builds propagate_model, which propagates it.
if(DEFINED DEPRIT_MODEL_THEORY_DIR)
  deprit_add_theory(model_theory "${DEPRIT_MODEL_THEORY_DIR}")
  add_executable(propagate_model propagate_model.cpp)
  target_link_libraries(propagate_model PRIVATE deprit::deprit model_theory)
endif()
