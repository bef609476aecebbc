# The rig example (C, or Python with PYTHON set) and `magcal verify
# --fit-correction --out` on the same session: the same report bytes and
# the same calibration JSON. Run with cmake -DCLI=... -DEXAMPLE=...
# [-DPYTHON=...] -DCAL=... -DSESSION=... -DWORK=... -P compare_rig.cmake
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${CLI} verify ${SESSION} --calibration ${CAL} --reference encoder --fit-correction
                        --out ${WORK}/cli.json
                RESULT_VARIABLE cli_rc OUTPUT_VARIABLE cli_out ERROR_VARIABLE cli_err)
if(NOT cli_rc EQUAL 0)
  message(FATAL_ERROR "magcal verify failed (${cli_rc}): ${cli_err}")
endif()
if(PYTHON)
  set(run ${PYTHON} ${EXAMPLE})
else()
  set(run ${EXAMPLE})
endif()
execute_process(COMMAND ${run} ${CAL} ${SESSION} ${WORK}/example.json
                RESULT_VARIABLE ex_rc OUTPUT_VARIABLE ex_out ERROR_VARIABLE ex_err)
if(NOT ex_rc EQUAL 0)
  message(FATAL_ERROR "the example failed (${ex_rc}): ${ex_err}")
endif()
if(NOT ex_out STREQUAL cli_out)
  file(WRITE ${WORK}/cli.txt "${cli_out}")
  file(WRITE ${WORK}/example.txt "${ex_out}")
  message(FATAL_ERROR "the example's report differs from magcal verify's: diff ${WORK}/cli.txt ${WORK}/example.txt")
endif()
file(READ ${WORK}/cli.json cli_json)
file(READ ${WORK}/example.json ex_json)
if(NOT ex_json STREQUAL cli_json)
  message(FATAL_ERROR "the example's calibration differs from magcal verify --out's: diff ${WORK}/cli.json ${WORK}/example.json")
endif()
string(FIND "${ex_out}" "after the correction" has_after)
string(FIND "${ex_json}" "\"correction\"" has_correction)
if(has_after EQUAL -1 OR has_correction EQUAL -1)
  message(FATAL_ERROR "no card after the correction, or no correction in the JSON")
endif()
message(STATUS "the example prints magcal verify --fit-correction's report and saves its calibration, byte for byte")
