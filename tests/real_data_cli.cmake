# Runs the native CLI on one real recording from MAGCAL_REAL_DATA_DIR, which
# lives outside the project (tests/CMakeLists.txt disables the test when the
# file is absent at configure time).
# -D CLI=... -D FILE=... -D "ARGS=--x mag_y --y mag_z"
if(NOT EXISTS "${FILE}")
  message(FATAL_ERROR "${FILE} is absent (real data live outside the project)")
endif()
separate_arguments(args UNIX_COMMAND "${ARGS}")
execute_process(COMMAND ${CLI} calibrate ${FILE} ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "magcal calibrate ${FILE} failed (${rc}): ${err}")
endif()
# The grade follows the predicted roll error (docs/method.md, section 9): the
# hand-held recording about a vertical axis, whose tilt leaves a 10% residual,
# honestly grades E (6.3 deg predicted; its gyro says 18 deg).
if(NOT out MATCHES "quality: [ABCDE]")
  message(FATAL_ERROR "no quality grade in the report")
endif()
