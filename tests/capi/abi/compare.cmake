# Runs the consumer built against the 0.2 header (OLD) and the one using
# parameters and field names (NEW); their output must be identical.
foreach(which OLD NEW)
  execute_process(COMMAND ${${which}} RESULT_VARIABLE rc OUTPUT_VARIABLE out_${which} ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${${which}} failed (${rc}): ${err}")
  endif()
endforeach()
if(NOT out_OLD STREQUAL out_NEW)
  message(FATAL_ERROR "the 0.2-header build and the current one disagree:\n--- 0.2\n${out_OLD}--- current\n${out_NEW}")
endif()
message(STATUS "same output from the 0.2 header and the current one:\n${out_OLD}")
