# deprit generate --gauge paper against the default zero-mean gauge: the first stage's
# K1_4 (3.5) and the first transformation's equations differ, the double-averaged K2_m
# (3.7) and the frequencies (3.9) are the same series; each theory.json records its order
# and gauge. -DDEPRIT=... -DWORK=dir
foreach(gauge zero-mean paper)
  execute_process(COMMAND "${DEPRIT}" --quiet generate --order 4 --gauge ${gauge} --no-cpp --out "${WORK}/${gauge}"
    RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "deprit generate --gauge ${gauge}: exit status ${rc}\n${err}")
  endif()
  file(READ "${WORK}/${gauge}/theory.json" json)
  if(NOT json MATCHES "\n  \"properties\": {\"order\": \"4\", \"gauge\": \"${gauge}\", \"model\": \"")
    message(FATAL_ERROR "theory.json of --gauge ${gauge} does not record its order and gauge")
  endif()
endforeach()
function(show gauge name out)
  execute_process(COMMAND "${DEPRIT}" show ${name} --theory "${WORK}/${gauge}/theory.json" --format json
    RESULT_VARIABLE rc OUTPUT_VARIABLE text ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "deprit show ${name} (${gauge}): exit status ${rc}\n${err}")
  endif()
  set(${out} "${text}" PARENT_SCOPE)
endfunction()
foreach(name K1_4 T1_direct_L K2_4 n_mu n_nu n_ell K1_2)
  show(zero-mean ${name} a)
  show(paper ${name} b)
  if(name MATCHES "^(K1_4|T1_direct_L)$")
    if(a STREQUAL b)
      message(FATAL_ERROR "${name} is the same under both gauges: it must depend on the gauge")
    endif()
  elseif(NOT a STREQUAL b)
    message(FATAL_ERROR "${name} differs between the gauges:\nzero-mean: ${a}\npaper: ${b}")
  endif()
endforeach()
