# deprit_embed_text (cmake/EmbedText.cmake) in a project of its own, three times: a text with
# quotes, brackets, backslashes and semicolons is embedded verbatim; a text that holds the
# literal's closing delimiter, or a carriage return, fails the configure with a message.
# Usage: cmake -DSOURCE=repo -DWORK=dir -P embed_text.cmake
file(REMOVE_RECURSE ${WORK})
set(project ${WORK}/project)
file(WRITE ${project}/CMakeLists.txt "cmake_minimum_required(VERSION 3.25)
project(embed NONE)
list(APPEND CMAKE_MODULE_PATH ${SOURCE}/cmake)
include(EmbedText)
deprit_embed_text(\${CMAKE_CURRENT_SOURCE_DIR}/input.txt \${CMAKE_CURRENT_BINARY_DIR}/out.cpp ns text header.hpp)
")

set(dollar "$")

function(configure case text expect)
  file(WRITE ${project}/input.txt "${text}")
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${project} -B ${WORK}/build-${case}
    RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(expect STREQUAL "ok")
    if(NOT status EQUAL 0)
      message(FATAL_ERROR "${case}: the configure failed: ${err}")
    endif()
    file(READ ${WORK}/build-${case}/out.cpp source)
    string(FIND "${source}" "R\"deprit_embed(${text})deprit_embed\"" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "${case}: the text is not embedded verbatim:\n${source}")
    endif()
  else()
    if(status EQUAL 0)
      message(FATAL_ERROR "${case}: the configure succeeded")
    endif()
    string(REGEX REPLACE "[ \t\n]+" " " err "${err}")  # CMake wraps its messages
    string(FIND "${err}" "${expect}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "${case}: the message lacks '${expect}': ${err}")
    endif()
  endif()
endfunction()

configure(verbatim "a = \"x\" ; [[b]] \\n \\\\ ) ( )\" )deprit\" ${dollar}{x} @x@\n# last line\n" ok)
configure(delimiter "x = \")deprit_embed\"\"\n" "the end of the raw string literal")
configure(carriage_return "x = 1\r\ny = 2\r\n" "carriage return")
message(STATUS "embed_text: verbatim, delimiter refused, carriage return refused")
