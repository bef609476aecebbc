find_package(doctest REQUIRED)

# Recordings by other people kept outside the repository (docs/evaluation.md,
# "Real recordings"): read in place where present, skipped with a message
# where not. The default is the folder the team keeps beside the checkout.
set(MAGCAL_REAL_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data/real" CACHE PATH
    "folder of the real recordings kept outside the repository")

# One doctest binary per area of the core, so a failure names its area.
set(MAGCAL_CORE_TESTS fit compensation calibration parser simulator tracker errors bad_inputs real_data evaluation
  joint_fit centre_model corruption atan2 saturation prediction formats tables quality threads systematic turns verify
  harmonic_fit device number_text)
add_library(magcal_doctest_main STATIC core/doctest_main.cpp)
target_link_libraries(magcal_doctest_main PUBLIC doctest::doctest)
target_compile_definitions(magcal_doctest_main PUBLIC DOCTEST_CONFIG_COLORS_NONE)
foreach(t ${MAGCAL_CORE_TESTS})
  add_executable(test_${t} core/test_${t}.cpp)
  target_link_libraries(test_${t} PRIVATE magcal_core magcal_eval magcal_doctest_main)
  target_include_directories(test_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core)
  target_compile_options(test_${t} PRIVATE ${MAGCAL_FP_FLAGS})
  target_compile_definitions(test_${t} PRIVATE
    MAGCAL_REAL_DATA_DIR="${MAGCAL_REAL_DATA_DIR}")
  set(filter)
  if(t STREQUAL device)
    set(filter --test-case-exclude=*random*)
  endif()
  add_test(NAME core.${t} COMMAND test_${t} ${filter})
endforeach()
# The device formatter's million random values are most of core.device's
# time: the unit tier runs the other cases, the slow tier those.
add_test(NAME core.device_random COMMAND test_device --test-case=*random*)
# The joint fit's block solve is tested directly (core/src/joint/joint_fit.hpp).
target_include_directories(test_joint_fit PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../core/src)
# The one harmonic centre fit is internal to the core (core/src/calibrate/harmonic_fit.hpp).
target_include_directories(test_harmonic_fit PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../core/src)
# fast_atan2 is internal to the core (core/src/util/fast_atan2.hpp).
target_include_directories(test_atan2 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../core/src)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/capi/CMakeLists.txt AND NOT EMSCRIPTEN)
  add_subdirectory(capi)
endif()

# Every fuzz reproducer (fuzz/regressions/) and seed (fuzz/corpus/) replayed
# through its fuzz target, without libFuzzer: ctest -R fuzz_regress.
if(NOT EMSCRIPTEN AND TARGET magcal_static AND EXISTS ${PROJECT_SOURCE_DIR}/fuzz/regression_tests.cmake)
  include(${PROJECT_SOURCE_DIR}/fuzz/regression_tests.cmake)
endif()

# The CLI on each real recording (skipped when MAGCAL_REAL_DATA_DIR lacks it).
if(TARGET magcal_cli)
  set(MAGCAL_REAL ${MAGCAL_REAL_DATA_DIR})
  set(MAGCAL_SUNSIDED ${MAGCAL_REAL}/sunsided_sensor_fusion/set-2_rotate-ccw-around)
  foreach(spec
      "sebkm|${MAGCAL_REAL}/sebkm_sensor_fusion/mag_bug_fixed.csv|--x 2 --y 3"
      "sunsided_z|${MAGCAL_SUNSIDED}-z-pointing-up__hmc5883l_compass.csv|--x mag_x --y mag_y"
      "sunsided_x|${MAGCAL_SUNSIDED}-x-pointing-forward__hmc5883l_compass.csv|--x mag_y --y mag_z"
      "sunsided_y|${MAGCAL_SUNSIDED}-y-pointing-left__hmc5883l_compass.csv|--x mag_x --y mag_z")
    string(REPLACE "|" ";" parts "${spec}")
    list(GET parts 0 name)
    list(GET parts 1 file)
    list(GET parts 2 args)
    add_test(NAME real_data.cli.${name}
      COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:magcal_cli> -DFILE=${file} "-DARGS=${args}"
              -P ${CMAKE_CURRENT_SOURCE_DIR}/real_data_cli.cmake)
    if(NOT EXISTS ${file})
      # Real data live outside the project: reported as "Not Run (Disabled)".
      set_tests_properties(real_data.cli.${name} PROPERTIES DISABLED TRUE)
    endif()
  endforeach()
endif()

# `magcal evaluate` options the doctest suite does not reach (it calls eval/
# directly): the partial-turn noise sweep, and a combination it refuses.
if(TARGET magcal_cli)
  add_test(NAME cli.evaluate_partial_noise_sweep COMMAND magcal_cli evaluate --partial-noise-sweep --seeds 1)
  set_tests_properties(cli.evaluate_partial_noise_sweep PROPERTIES
    PASS_REGULAR_EXPRESSION "no coupling, noise 4\n.*no coupling, noise 30\n.*joint robust \\(default\\)")
  add_test(NAME cli.evaluate_bad_combination COMMAND magcal_cli evaluate --partial-noise-sweep --fast)
  set_tests_properties(cli.evaluate_bad_combination PROPERTIES
    PASS_REGULAR_EXPRESSION "--partial-noise-sweep cannot be combined with --fast")
endif()

# The firmware's reference receiver (examples/firmware, plain C99, no
# library): the golden bytes of the core's encoder, in double and in float,
# as a version-2 receiver and as a version-1 one (MAGCAL_FW_PROTOCOL=1, which
# refuses the version-2 case with NAK,VERSION and stores its fallback).
if(NOT EMSCRIPTEN)
  foreach(protocol 2 1)
    foreach(real double float)
      set(name ${real})
      if(protocol EQUAL 1)
        set(name ${real}_v1)
      endif()
      add_executable(test_fw_receiver_${name} ${PROJECT_SOURCE_DIR}/examples/firmware/test_receiver.c
        ${PROJECT_SOURCE_DIR}/examples/firmware/magcal_receiver.c)
      set_target_properties(test_fw_receiver_${name} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
      target_compile_definitions(test_fw_receiver_${name} PRIVATE MAGCAL_FW_REAL=${real} MAGCAL_FW_PROTOCOL=${protocol})
      target_link_libraries(test_fw_receiver_${name} PRIVATE m)
      if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
        target_compile_options(test_fw_receiver_${name} PRIVATE -Wall -Wextra -Wpedantic -Werror)
      endif()
      add_test(NAME firmware.receiver_${name} COMMAND test_fw_receiver_${name} ${CMAKE_CURRENT_SOURCE_DIR}/data/device-protocol.golden)
    endforeach()
  endforeach()
endif()

# Native magcal send over a pseudo-terminal (socat) to the reference
# receiver: a calibration with a roll correction stored by a version-2
# receiver and read back bit for bit; refused by a version-1 one with
# NAK,VERSION and sent again in version 1 (tests/cli/test_send.py; exit 77,
# skipped, without socat).
find_program(MAGCAL_SEND_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(TARGET magcal_cli AND MAGCAL_SEND_PYTHON AND NOT EMSCRIPTEN)
  foreach(mode v2 v1)
    set(receiver test_fw_receiver_double)
    if(mode STREQUAL "v1")
      set(receiver test_fw_receiver_double_v1)
    endif()
    add_test(NAME cli.send_${mode}
      COMMAND ${MAGCAL_SEND_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_send.py $<TARGET_FILE:magcal_cli>
              $<TARGET_FILE:${receiver}> ${CMAKE_CURRENT_SOURCE_DIR}/data/verify-cal-corrected.json ${mode})
    set_tests_properties(cli.send_${mode} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
  endforeach()
endif()

# The real-data benchmark's fast subset with issue 26's criteria
# (eval/real/benchmark.py --check): the vendored recordings always, the
# ones outside the repository when MAGCAL_REAL_DATA_DIR holds them (skipped
# with a message otherwise). Needs Debian's python3 with NumPy.
find_program(MAGCAL_REAL_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(TARGET magcal_cli AND MAGCAL_REAL_PYTHON)
  execute_process(COMMAND ${MAGCAL_REAL_PYTHON} -c "import numpy" RESULT_VARIABLE magcal_no_numpy OUTPUT_QUIET ERROR_QUIET)
  if(magcal_no_numpy EQUAL 0)
    add_test(NAME real_data.benchmark
      COMMAND ${MAGCAL_REAL_PYTHON} ${PROJECT_SOURCE_DIR}/eval/real/benchmark.py --cli $<TARGET_FILE:magcal_cli>
              --data ${MAGCAL_REAL_DATA_DIR} --fast --check)
    set_tests_properties(real_data.benchmark PROPERTIES TIMEOUT 300)
  else()
    message(STATUS "real_data.benchmark not run: /usr/bin/python3 lacks numpy")
  endif()
endif()

# magcal batch and history end to end (tests/cli/test_batch.py): 200 simulated
# units and bad ones, made once by cli.batch.setup; Debian's python3 with
# its standard library (sqlite3 reads the database).
find_program(MAGCAL_BATCH_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(TARGET magcal_cli AND MAGCAL_BATCH_PYTHON)
  set(MAGCAL_BATCH_WORK ${CMAKE_CURRENT_BINARY_DIR}/batch)
  foreach(case setup equivalence jobs resume db operands errors findings)
    add_test(NAME cli.batch.${case}
      COMMAND ${MAGCAL_BATCH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_batch.py $<TARGET_FILE:magcal_cli>
              ${MAGCAL_BATCH_WORK} ${case})
    set_tests_properties(cli.batch.${case} PROPERTIES TIMEOUT 300)  # the sanitizer build is slower
    if(case STREQUAL "setup")
      set_tests_properties(cli.batch.${case} PROPERTIES FIXTURES_SETUP magcal_batch_units)
    else()
      set_tests_properties(cli.batch.${case} PROPERTIES FIXTURES_REQUIRED magcal_batch_units)
    endif()
  endforeach()
endif()

# Every calibrate option of cli/commands.json reaches the core's option table.
if(TARGET magcal_cli AND MAGCAL_BATCH_PYTHON)
  add_test(NAME cli.calibrate_options
    COMMAND ${MAGCAL_BATCH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_calibrate_options.py $<TARGET_FILE:magcal_cli>
            ${PROJECT_SOURCE_DIR}/cli/commands.json ${PROJECT_SOURCE_DIR}/examples/data/capture.csv)
endif()

# magcal calibrate and batch on the page's exported session, and the
# refusals of bad sessions (tests/cli/test_session.py).
if(TARGET magcal_cli AND MAGCAL_BATCH_PYTHON)
  add_test(NAME cli.session
    COMMAND ${MAGCAL_BATCH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_session.py $<TARGET_FILE:magcal_cli>
            ${CMAKE_CURRENT_SOURCE_DIR}/data/session-page.json ${CMAKE_CURRENT_BINARY_DIR}/session)
endif()

# Every option of cli/commands.json is exercised by some test
# (tests/cli/option_coverage.py), and the options nothing else reached are
# checked by their effect (tests/cli/test_options.py).
if(MAGCAL_BATCH_PYTHON)
  add_test(NAME cli.option_coverage COMMAND ${MAGCAL_BATCH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/option_coverage.py ${PROJECT_SOURCE_DIR})
endif()
if(TARGET magcal_cli AND MAGCAL_BATCH_PYTHON)
  add_test(NAME cli.options COMMAND ${MAGCAL_BATCH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_options.py $<TARGET_FILE:magcal_cli>
           ${CMAKE_CURRENT_BINARY_DIR}/options)
  set_tests_properties(cli.options PROPERTIES TIMEOUT 300)
endif()

# The core's stage folders include each other without a cycle, and the
# public headers include no private one (docs/architecture.md, "Layers").
if(MAGCAL_BATCH_PYTHON)
  add_test(NAME core.include_layers COMMAND ${MAGCAL_BATCH_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/include-layers.py)
endif()

# Tiers (docs/testing.md): unit (the inner loop, scripts/check.sh), slow
# (evaluations and end-to-end batches), real-data (recordings by other
# people), consumer (programs built against the installed library).
get_property(magcal_tests DIRECTORY PROPERTY TESTS)
foreach(t IN LISTS magcal_tests)
  if(t MATCHES "^real_data\\.")
    set(tier real-data)
  elseif(t MATCHES "^cli\\.(evaluate|batch)" OR t MATCHES "^core\\.(evaluation|quality|prediction|centre_model|systematic|device_random)$")
    set(tier slow)
  else()
    set(tier unit)
  endif()
  set_property(TEST ${t} APPEND PROPERTY LABELS ${tier})
endforeach()

# A parallel ctest in a clean folder (the test command's) has no timings to
# order by: the long tests first, so that none starts last while the other
# cores idle. Seconds in Release (CTestCostData.txt, 2026-12-25);
# capi.python_install_from_source has its own (tests/capi).
foreach(spec core.device_random=35 cli.option_coverage=11 core.centre_model=9 core.quality=8 core.evaluation=5
    cli.options=4 real_data.benchmark=3)
  string(REPLACE "=" ";" spec "${spec}")
  list(GET spec 0 t)
  list(GET spec 1 cost)
  if(TEST ${t})
    set_tests_properties(${t} PROPERTIES COST ${cost})
  endif()
endforeach()
