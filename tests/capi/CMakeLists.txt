# C API tests (all named capi.*): C99 unit tests over the shared and static
# libraries, the exported symbol list, the CLI, the Python example and an
# outside project built against an install.
set(MAGCAL_ROOT ${magcal_SOURCE_DIR})
# cmake -D... must come before -P, so the script goes last; list items in
# -DCMD and -DCOMPARE are separated by '|' (add_test would split on ';').
function(cli_test name)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} ${ARGN} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
endfunction()

foreach(t test_capi test_capi_parser test_capi_tracker test_capi_bad_inputs test_capi_bad_text test_capi_locale
          test_capi_params test_capi_columns)
  add_executable(${t} ${t}.c)
  target_link_libraries(${t} PRIVATE magcal_shared m)
  set_target_properties(${t} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(${t} PRIVATE -Wall -Wextra -Wpedantic -Werror)
  add_test(NAME capi.${t} COMMAND ${t})
endforeach()

# magcal_verify against the native CLI's `magcal verify --json` on one capture.
add_executable(test_capi_verify test_capi_verify.c)
target_link_libraries(test_capi_verify PRIVATE magcal_shared m)
set_target_properties(test_capi_verify PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(test_capi_verify PRIVATE -Wall -Wextra -Wpedantic -Werror)
if(TARGET magcal_cli)
  add_test(NAME capi.test_capi_verify COMMAND test_capi_verify ${MAGCAL_ROOT}/tests/data/verify-rig.csv
           ${MAGCAL_ROOT}/tests/data/verify-cal.json $<TARGET_FILE:magcal_cli>
           ${MAGCAL_ROOT}/tests/data/verify-rig-distorted.csv ${MAGCAL_ROOT}/tests/data/verify-cal-distorted.json)
endif()

# magcal_device_*: the golden bytes, and the reference receiver
# (examples/firmware) answering the host's lines, storing double and float.
foreach(real double float)
  add_executable(test_capi_device_${real} test_capi_device.c ${MAGCAL_ROOT}/examples/firmware/magcal_receiver.c)
  target_include_directories(test_capi_device_${real} PRIVATE ${MAGCAL_ROOT}/examples/firmware)
  target_compile_definitions(test_capi_device_${real} PRIVATE MAGCAL_FW_REAL=${real})
  target_link_libraries(test_capi_device_${real} PRIVATE magcal_shared m)
  set_target_properties(test_capi_device_${real} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(test_capi_device_${real} PRIVATE -Wall -Wextra -Wpedantic -Werror)
  add_test(NAME capi.device_${real} COMMAND test_capi_device_${real} ${MAGCAL_ROOT}/tests/data/device-protocol.golden)
endforeach()

# A program with only dlopen/dlsym (links neither library) calibrates the
# bundled capture and a turns log and prints the CLI's bytes.
add_executable(test_capi_dlopen test_capi_dlopen.c)
target_include_directories(test_capi_dlopen PRIVATE ${MAGCAL_ROOT}/capi/include)
target_link_libraries(test_capi_dlopen PRIVATE ${CMAKE_DL_LIBS} m)
set_target_properties(test_capi_dlopen PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(test_capi_dlopen PRIVATE -Wall -Wextra -Wpedantic -Werror)
add_dependencies(test_capi_dlopen magcal_shared)
if(TARGET magcal_cli)
  add_test(NAME capi.test_capi_dlopen COMMAND test_capi_dlopen $<TARGET_FILE:magcal_shared>
           ${MAGCAL_ROOT}/examples/data/capture.csv ${MAGCAL_ROOT}/examples/data/motioncal-raw.txt
           $<TARGET_FILE:magcal_cli>)
endif()

# The same test over libmagcal.a proves the archive is self-contained.
add_executable(test_capi_static test_capi.c)
target_link_libraries(test_capi_static PRIVATE magcal_static)
set_target_properties(test_capi_static PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
add_test(NAME capi.test_capi_static COMMAND test_capi_static)

add_executable(test_capi_header_cxx header_cxx.cpp)
target_link_libraries(test_capi_header_cxx PRIVATE magcal_shared)
target_compile_options(test_capi_header_cxx PRIVATE -Wall -Wextra -Wpedantic -Werror)
add_test(NAME capi.header_cxx COMMAND test_capi_header_cxx)

add_test(NAME capi.symbols COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:magcal_shared> -DNM=${CMAKE_NM}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.cmake)

add_test(NAME capi.consumer COMMAND ${CMAKE_COMMAND} -DBUILD_ROOT=${CMAKE_BINARY_DIR}
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
         "-DGENERATOR=${CMAKE_GENERATOR}" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(capi.consumer PROPERTIES TIMEOUT 300)

# The installed magcal.pc: a plain cc build with pkg-config's flags only.
find_program(MAGCAL_PKG_CONFIG NAMES pkg-config pkgconf)
if(MAGCAL_PKG_CONFIG)
  add_test(NAME capi.pkgconfig COMMAND ${CMAKE_COMMAND} -DBUILD_ROOT=${CMAKE_BINARY_DIR}
           -DWORK=${CMAKE_CURRENT_BINARY_DIR}/pkgconfig -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
           -DCC=${CMAKE_C_COMPILER} -DPKG_CONFIG=${MAGCAL_PKG_CONFIG} -DVERSION=${PROJECT_VERSION}
           -P ${CMAKE_CURRENT_SOURCE_DIR}/run_pkgconfig.cmake)
  set_tests_properties(capi.pkgconfig PROPERTIES TIMEOUT 120)
else()
  message(WARNING "pkg-config not found: capi.pkgconfig is not run (apt-get install pkg-config)")
endif()

# The Python package (capi/python): its wheel (the in-tree backend, offline,
# packaging this libmagcal.so) installed into a fresh venv over Debian's
# python3 (NumPy, pytest; pyserial, pandas and mypy for the tests that need
# them), pytest on it: a rig's capture on a pty, the CLI's numbers, the
# firmware receiver over a pty.
find_program(MAGCAL_DEBIAN_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(MAGCAL_DEBIAN_PYTHON)
  execute_process(COMMAND ${MAGCAL_DEBIAN_PYTHON} -c "import numpy, pytest, venv"
                  RESULT_VARIABLE _magcal_py_ok OUTPUT_QUIET ERROR_QUIET)
  if(_magcal_py_ok EQUAL 0)
    add_test(NAME capi.python_package COMMAND bash ${MAGCAL_ROOT}/capi/python/build_and_test.sh $<TARGET_FILE:magcal_shared>)
    set_tests_properties(capi.python_package PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "[0-9]+ passed"
                         FAIL_REGULAR_EXPRESSION "[0-9]+ failed"
                         ENVIRONMENT "MAGCAL_TEST_DATA=${MAGCAL_ROOT}/tests/data;MAGCAL_CLI=$<$<TARGET_EXISTS:magcal_cli>:$<TARGET_FILE:magcal_cli>>;MAGCAL_RECEIVER=$<TARGET_FILE:test_fw_receiver_double>")
    # The one command of the README, `pip install ./capi/python`, in a fresh
    # venv: CMake builds libmagcal (in build/python-native, kept: a rerun
    # only relinks) and the installed package runs its tests. The first run
    # compiles the core once more (minutes on 2 cores).
    add_test(NAME capi.python_install_from_source
             COMMAND bash ${MAGCAL_ROOT}/capi/python/install_from_source.sh ${CMAKE_BINARY_DIR}/python-native)
    # The longest test by far (it compiles the core): COST makes a parallel
    # ctest in a clean folder, which has no timings yet, start it first.
    set_tests_properties(capi.python_install_from_source PROPERTIES COST 1000 TIMEOUT 1800 PASS_REGULAR_EXPRESSION "[0-9]+ passed"
                         FAIL_REGULAR_EXPRESSION "[0-9]+ failed"
                         ENVIRONMENT "MAGCAL_CLI=$<$<TARGET_EXISTS:magcal_cli>:$<TARGET_FILE:magcal_cli>>;MAGCAL_RECEIVER=$<TARGET_FILE:test_fw_receiver_double>")
  else()
    message(STATUS "capi.python_package not run: /usr/bin/python3 lacks numpy, pytest or venv")
  endif()
endif()

# magcal added by another project: tests, examples, CLI and eval default OFF.
add_test(NAME capi.subproject_defaults
         COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/subproject -B ${CMAKE_CURRENT_BINARY_DIR}/subproject
                 -DMAGCAL_SOURCE=${MAGCAL_ROOT} -DCMAKE_BUILD_TYPE=Release "-G${CMAKE_GENERATOR}")
set_tests_properties(capi.subproject_defaults PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "libraries only")

if(TARGET example_c_rig AND TARGET magcal_cli)
  add_test(NAME capi.example_c_rig
    COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:magcal_cli> -DEXAMPLE=$<TARGET_FILE:example_c_rig>
            -DCAL=${MAGCAL_ROOT}/tests/data/verify-cal-distorted.json -DSESSION=${MAGCAL_ROOT}/tests/data/verify-rig-distorted.csv
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/example_c_rig -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_rig.cmake)
endif()
find_program(MAGCAL_RIG_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(TARGET magcal_cli AND MAGCAL_RIG_PYTHON)
  add_test(NAME capi.example_python_rig
    COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:magcal_cli> -DEXAMPLE=${MAGCAL_ROOT}/examples/python/rig.py
            -DPYTHON=${MAGCAL_RIG_PYTHON}
            -DCAL=${MAGCAL_ROOT}/tests/data/verify-cal-distorted.json -DSESSION=${MAGCAL_ROOT}/tests/data/verify-rig-distorted.csv
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/example_python_rig -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_rig.cmake)
  set_tests_properties(capi.example_python_rig PROPERTIES ENVIRONMENT "MAGCAL_LIB=$<TARGET_FILE:magcal_shared>")
endif()
if(TARGET example_c_calibrate)
  add_test(NAME capi.example_c COMMAND example_c_calibrate)
  add_test(NAME capi.example_cpp COMMAND example_cpp_calibrate)
  set_tests_properties(capi.example_c capi.example_cpp PROPERTIES PASS_REGULAR_EXPRESSION "roll error: 0\\.[0-9]+ deg")
  add_test(NAME capi.example_c_track COMMAND example_c_track)
  set_tests_properties(capi.example_c_track PROPERTIES
    PASS_REGULAR_EXPRESSION "fixed calibration [0-9.]+ deg, tracker 0\\.[0-9]+ deg, smoothed 0\\.[0-9]+ deg")
endif()

# The example uses the package (NumPy): Debian's python3, as capi.python_package.
if(MAGCAL_DEBIAN_PYTHON AND _magcal_py_ok EQUAL 0)
  add_test(NAME capi.python_example
           COMMAND ${MAGCAL_DEBIAN_PYTHON} ${MAGCAL_ROOT}/examples/python/calibrate.py $<TARGET_FILE:magcal_shared>)
  set_tests_properties(capi.python_example PROPERTIES PASS_REGULAR_EXPRESSION "K = .*b = .*azimuth")
  add_test(NAME capi.python_example_csv
           COMMAND ${MAGCAL_DEBIAN_PYTHON} ${MAGCAL_ROOT}/examples/python/calibrate.py $<TARGET_FILE:magcal_shared>
                   ${MAGCAL_ROOT}/examples/data/capture.csv)
  set_tests_properties(capi.python_example_csv PROPERTIES PASS_REGULAR_EXPRESSION "K = .*b = .*azimuth")
endif()

if(TARGET magcal_cli)
  set(CLI $<TARGET_FILE:magcal_cli>)
  set(CAPTURE ${MAGCAL_ROOT}/examples/data/capture.csv)
  set(OUT ${CMAKE_CURRENT_BINARY_DIR})
  cli_test(capi.cli.help "-DCMD=${CLI}|calibrate|--help" "-DSTDOUT_RE=--method.*--out")
  cli_test(capi.cli.help_commands "-DCMD=${CLI}|--help" "-DSTDOUT_RE=calibrate.*apply.*simulate")
  cli_test(capi.cli.help_apply "-DCMD=${CLI}|apply|--help" "-DSTDOUT_RE=--calibration")
  cli_test(capi.cli.help_simulate "-DCMD=${CLI}|simulate|--help" "-DSTDOUT_RE=--seed")
  cli_test(capi.cli.calibrate "-DCMD=${CLI}|calibrate|${CAPTURE}|--out|${OUT}/capture.json"
                   "-DSTDOUT_RE=K = .*b = .*azimuth.*quality: [A-F]")
  set_tests_properties(capi.cli.calibrate PROPERTIES FIXTURES_SETUP capi_cli_json)
  cli_test(capi.cli.calibrate_json_stdin "-DCMD=${CLI}|calibrate|-|--json|--method|mse|--fit|lsq" -DSTDIN=${CAPTURE}
                   "-DSTDOUT_RE=\"schema\": \"magcal.calibration\".*\"method\": \"mse\"")
  cli_test(capi.cli.calibrate_document "-DCMD=${CLI}|calibrate|${CAPTURE}|--document" "-DSTDOUT_RE=method mse, fit lsq, k_form document")
  cli_test(capi.cli.apply "-DCMD=${CLI}|apply|--calibration|${OUT}/capture.json|${CAPTURE}"
                   "-DSTDOUT_RE=^x,y,roll_deg\n-?[0-9][-0-9.e+]*,-?[0-9][-0-9.e+]*,-?[0-9][0-9.]*\n")
  set_tests_properties(capi.cli.apply PROPERTIES FIXTURES_REQUIRED capi_cli_json)
  cli_test(capi.cli.simulate "-DCMD=${CLI}|simulate|--seed|3|--azimuths|0,90|--samples|10|--turns|2"
                   "-DSTDOUT_RE=^azimuth_deg,x,y\n(0,[^\n]+\n)+(90,[^\n]+\n)+$")
  # The bundled capture is exactly what its documented command writes.
  cli_test(capi.cli.simulate_capture "-DCMD=${CLI}|simulate|--seed|42|--drift|3|--out|${OUT}/capture42.csv"
                   "-DCOMPARE=${OUT}/capture42.csv|${CAPTURE}")
  cli_test(capi.cli.bad_input "-DCMD=${CLI}|calibrate|${CMAKE_CURRENT_SOURCE_DIR}/data/bad_capture.csv" -DEXPECT_RC=nonzero
                   "-DSTDERR_RE=bad_capture.csv:3: .*TOO_FEW_SAMPLES")
  cli_test(capi.cli.missing_file "-DCMD=${CLI}|calibrate|${OUT}/no_such_file.csv" -DEXPECT_RC=nonzero
                   "-DSTDERR_RE=no_such_file.csv: cannot open")
  cli_test(capi.cli.bad_option "-DCMD=${CLI}|calibrate|${CAPTURE}|--method|best" -DEXPECT_RC=2 "-DSTDERR_RE=--method")
  cli_test(capi.cli.bad_value "-DCMD=${CLI}|simulate|--turns|many" -DEXPECT_RC=2 "-DSTDERR_RE=--turns")
  cli_test(capi.cli.bad_calibration "-DCMD=${CLI}|apply|--calibration|${CAPTURE}|${CAPTURE}" -DEXPECT_RC=nonzero
                   "-DSTDERR_RE=capture.csv: .*PARSE_ERROR")
  # The core's hidden k_form is refused like any unknown name, with the choices.
  cli_test(capi.cli.hidden_choice "-DCMD=${CLI}|calibrate|${CAPTURE}|--k-form|document_raw" -DEXPECT_RC=2
                   "-DSTDERR_RE=^magcal calibrate: option --k-form: unknown value 'document_raw' \\(symmetric, document\\)\n$")
  # Header-less lines of 4 numbers: one usage error naming what to choose.
  cli_test(capi.cli.header_less_columns "-DCMD=${CLI}|calibrate|${CMAKE_CURRENT_SOURCE_DIR}/data/four_columns.csv" -DEXPECT_RC=2
                   "-DSTDERR_RE=^magcal calibrate: [^\n]*four_columns.csv:1: 4 columns and no header: [^\n]*0 to 3: --x N --y N \\[--azimuth N\\]\n$")
  # Under the joint method --fit names only the starting fit.
  cli_test(capi.cli.starting_fit "-DCMD=${CLI}|calibrate|${CAPTURE}|--fit|taubin" "-DSTDOUT_RE=method joint, starting fit taubin, k_form")
  # Lines outside --rows are counted as such, in the text and the JSON.
  cli_test(capi.cli.rows_counted "-DCMD=${CLI}|calibrate|${CAPTURE}|--rows|2:1441"
                   "-DSTDOUT_RE=input: 2881 lines: 1440 samples in 4 azimuth sets, 0 blank or comment, 1440 outside --rows/--time, 1 header, 0 rejected")
  cli_test(capi.cli.rows_counted_json "-DCMD=${CLI}|calibrate|${CAPTURE}|--rows|2:1441|--json"
                   "-DSTDOUT_RE=\"skipped\": 0,[ \n]*\"unselected\": 1440,")
endif()

# The ABI rule (capi/include/magcal.h): a consumer built against the 0.2
# header runs against this library and prints what the same program prints
# with options by parameter and fields by name.
# The 0.2 header is kept byte for byte as a fixture (not a source the
# project edits) and copied where the consumer finds it as magcal.h.
configure_file(abi/magcal-0.2.h.frozen ${CMAKE_CURRENT_BINARY_DIR}/abi-v0.2/magcal.h COPYONLY)
add_executable(test_capi_abi_v0_2 abi/consumer.c)
target_include_directories(test_capi_abi_v0_2 BEFORE PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/abi-v0.2)
add_executable(test_capi_abi_current abi/consumer.c)
target_compile_definitions(test_capi_abi_current PRIVATE MAGCAL_ABI_PARAMETERS)
foreach(t test_capi_abi_v0_2 test_capi_abi_current)
  target_link_libraries(${t} PRIVATE magcal_shared m)
  set_target_properties(${t} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(${t} PRIVATE -Wall -Wextra -Wpedantic -Werror)
endforeach()
add_test(NAME capi.abi_old_header
         COMMAND ${CMAKE_COMMAND} -DOLD=$<TARGET_FILE:test_capi_abi_v0_2> -DNEW=$<TARGET_FILE:test_capi_abi_current>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/abi/compare.cmake)

# Tiers (docs/testing.md): programs built or installed against the library
# are consumer; the rest unit.
get_property(magcal_capi_tests DIRECTORY PROPERTY TESTS)
foreach(t IN LISTS magcal_capi_tests)
  if(t MATCHES "^capi\\.(consumer|pkgconfig|subproject_defaults|python_package|python_install_from_source|python_example|python_example_csv|example_c|example_cpp|example_c_track|abi_old_header)$")
    set_property(TEST ${t} APPEND PROPERTY LABELS consumer)
  else()
    set_property(TEST ${t} APPEND PROPERTY LABELS unit)
  endif()
endforeach()
