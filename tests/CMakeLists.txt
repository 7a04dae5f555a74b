# cmocka unit tests, one program per module concern (STYLE C7), registered in CTest.
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

add_library(titop_testutil STATIC common/testutil.c)
target_include_directories(titop_testutil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_compile_definitions(titop_testutil PUBLIC TITOP_SHARED_DATA_DIR="${TITOP_SHARED_DATA}" TITOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(titop_testutil PUBLIC titop PkgConfig::CMOCKA PkgConfig::LAPACKE m)
target_compile_options(titop_testutil PRIVATE ${TITOP_WARN})

# titop_add_test(<module> <concern>): tests/<module>/test_<module>_<concern>.c
function(titop_add_test module concern)
  set(name test_${module}_${concern})
  add_executable(${name} ${module}/${name}.c)
  target_link_libraries(${name} PRIVATE titop_testutil)
  target_compile_options(${name} PRIVATE ${TITOP_WARN})
  add_test(NAME ${module}.${concern} COMMAND ${name})
  set_tests_properties(${module}.${concern} PROPERTIES
    ENVIRONMENT "OPENBLAS_NUM_THREADS=1;CMOCKA_MESSAGE_OUTPUT=STDOUT" LABELS ${module})
endfunction()

# Every tests/<module>/test_<module>_<concern>.c is a test program (STYLE C7).
foreach(module core lft elements assembly io fem analysis cli sim metrics mission campaign)
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/test_${module}_*.c)
  foreach(src ${test_sources})
    get_filename_component(stem ${src} NAME_WE)
    string(REPLACE "test_${module}_" "" concern ${stem})
    titop_add_test(${module} ${concern})
  endforeach()
endforeach()

# Interoperability with a real third-party program: numpy's Philox.
find_program(TITOP_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_executable(rng_dump core/rng_dump.c)
target_link_libraries(rng_dump PRIVATE titop)
target_compile_options(rng_dump PRIVATE ${TITOP_WARN})
if(TITOP_SYSTEM_PYTHON)
  add_test(NAME core.rng_numpy COMMAND ${TITOP_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/core/test_core_rng_numpy.py
    $<TARGET_FILE:rng_dump>)
  set_tests_properties(core.rng_numpy PROPERTIES LABELS "core;interop")
endif()

# The ctypes binding, run by Debian's interpreter (which has numpy).
if(TITOP_SYSTEM_PYTHON)
  add_test(NAME python.binding COMMAND ${TITOP_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_binding.py)
  set(py_env "TITOP_LIB=$<TARGET_FILE:titop>;OPENBLAS_NUM_THREADS=1")
  if(TITOP_SANITIZE)
    # An ASan-instrumented library loaded by an uninstrumented interpreter needs the
    # ASan runtime first; the interpreter's own allocations are not ours to leak-check.
    execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan_rt
      OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND py_env "LD_PRELOAD=${asan_rt}" "ASAN_OPTIONS=detect_leaks=0")
  endif()
  set_tests_properties(python.binding PROPERTIES LABELS "python;interop" ENVIRONMENT "${py_env}")
endif()

# Install rules, the exported CMake package and the pkg-config file, used by a downstream project.
if(NOT TITOP_SANITIZE)
  add_test(NAME install.consumer COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(install.consumer PROPERTIES LABELS install)
endif()

# ---- io interop: titop's .mat and CSV files read by real clients (docs/io.md) ----
# io_dump writes the exported files and titop's own reference values; test_io_scipy.py
# checks them with scipy/numpy (it only runs io_dump, it loads no titop code itself, so it
# needs no ASan preload), test_io_octave.m with Octave's load, lft and freqresp.
# Both exit 77 (skipped) when their client is missing.
add_executable(io_dump io/io_dump.c)
target_include_directories(io_dump PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/io)
target_link_libraries(io_dump PRIVATE titop_testutil)
target_compile_options(io_dump PRIVATE ${TITOP_WARN})
set(io_env "OPENBLAS_NUM_THREADS=1")
if(TITOP_SYSTEM_PYTHON)
  add_test(NAME io.scipy COMMAND ${TITOP_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/io/test_io_scipy.py
    $<TARGET_FILE:io_dump> ${CMAKE_CURRENT_BINARY_DIR}/io_scipy)
else()
  add_test(NAME io.scipy COMMAND sh -c "echo 'SKIP: /usr/bin/python3 not found (scipy interop test)'; exit 77")
endif()
set_tests_properties(io.scipy PROPERTIES LABELS "io;interop" SKIP_RETURN_CODE 77 ENVIRONMENT "${io_env}")
find_program(TITOP_OCTAVE_CLI NAMES octave-cli)
if(TITOP_OCTAVE_CLI)
  set(io_octave_dir ${CMAKE_CURRENT_BINARY_DIR}/io_octave)
  file(MAKE_DIRECTORY ${io_octave_dir})
  add_test(NAME io.octave_files COMMAND io_dump write ${io_octave_dir})
  set_tests_properties(io.octave_files PROPERTIES LABELS "io;interop" FIXTURES_SETUP io_octave_files
    ENVIRONMENT "${io_env}")
  add_test(NAME io.octave COMMAND ${TITOP_OCTAVE_CLI} --no-init-file --no-history --quiet
    --path ${PROJECT_SOURCE_DIR}/docs/matlab ${CMAKE_CURRENT_SOURCE_DIR}/io/test_io_octave.m ${io_octave_dir}
    $<TARGET_FILE:io_dump>)
  set_tests_properties(io.octave PROPERTIES LABELS "io;interop" SKIP_RETURN_CODE 77 FIXTURES_REQUIRED io_octave_files
    ENVIRONMENT "${io_env}")
else()
  add_test(NAME io.octave COMMAND sh -c "echo 'SKIP: octave-cli not found (Octave interop test)'; exit 77")
  set_tests_properties(io.octave PROPERTIES LABELS "io;interop" SKIP_RETURN_CODE 77)
endif()

# ---- the spec, the titop command and the binding (docs/spec.md): real clients ----
if(TITOP_SYSTEM_PYTHON)
  add_test(NAME io.spec_schema COMMAND ${TITOP_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/io/test_io_spec_schema.py)
  set_tests_properties(io.spec_schema PROPERTIES LABELS "io;interop" ENVIRONMENT "TITOP_CLI=$<TARGET_FILE:titop_cli>")
  add_test(NAME python.spec COMMAND ${TITOP_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/python/test_spec.py)
  set_tests_properties(python.spec PROPERTIES LABELS "python;interop" ENVIRONMENT
    "${py_env};TITOP_CLI=$<TARGET_FILE:titop_cli>;TITOP_SPCM_EXAMPLE=$<TARGET_FILE:spcm_build>")
  add_test(NAME python.metrics COMMAND ${TITOP_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/python/test_metrics.py)
  set_tests_properties(python.metrics PROPERTIES LABELS "python;interop" ENVIRONMENT "${py_env}")
  add_test(NAME cli.bad_specs COMMAND ${TITOP_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_bad_specs.py)
  set_tests_properties(cli.bad_specs PROPERTIES LABELS "cli;interop" ENVIRONMENT "TITOP_CLI=$<TARGET_FILE:titop_cli>")
  # the analysis verbs (issue 7) against scipy/numpy dense solves and Octave's documented values
  add_test(NAME cli.analysis COMMAND ${TITOP_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_analysis.py)
  set_tests_properties(cli.analysis PROPERTIES LABELS "cli;interop" ENVIRONMENT "TITOP_CLI=$<TARGET_FILE:titop_cli>")
  add_test(NAME io.spec_los COMMAND ${TITOP_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/io/test_io_spec_los.py)
  set_tests_properties(io.spec_los PROPERTIES LABELS "io;interop" ENVIRONMENT "TITOP_CLI=$<TARGET_FILE:titop_cli>")
  add_test(NAME cli.metrics COMMAND ${TITOP_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_metrics.py)
  set_tests_properties(cli.metrics PROPERTIES LABELS "cli;interop" ENVIRONMENT "TITOP_CLI=$<TARGET_FILE:titop_cli>")
  add_test(NAME cli.fem COMMAND ${TITOP_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_fem.py)
  set_tests_properties(cli.fem PROPERTIES LABELS "cli;interop"
    ENVIRONMENT "TITOP_CLI=$<TARGET_FILE:titop_cli>;TITOP_SHARED_DATA=${TITOP_SHARED_DATA}")
  # the simulator's interfaces: titop sim / linearize, a controller library, the binding's Sim
  set(sim_env "TITOP_CLI=$<TARGET_FILE:titop_cli>;OPENBLAS_NUM_THREADS=1")
  if(TITOP_BUILD_EXAMPLES)
    list(APPEND sim_env "TITOP_PD_CONTROLLER=$<TARGET_FILE:pd_controller>")
  endif()
  add_test(NAME cli.sim COMMAND ${TITOP_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_sim.py)
  set_tests_properties(cli.sim PROPERTIES LABELS "cli;sim;interop" ENVIRONMENT "${sim_env}")
  add_test(NAME python.sim COMMAND ${TITOP_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/python/test_sim.py)
  set_tests_properties(python.sim PROPERTIES LABELS "python;sim;interop" ENVIRONMENT "${py_env};${sim_env}")
  # the mission report (issue 9): tables vs numpy, PNGs, a headless browser, a user controller
  set(mission_env "${sim_env}")
  if(NOT TITOP_SANITIZE)
    list(APPEND mission_env "TITOP_MISSION_SPCM=1")
  endif()
  add_test(NAME cli.mission COMMAND ${TITOP_SYSTEM_PYTHON} -m pytest -q -s -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_mission.py)
  set_tests_properties(cli.mission PROPERTIES LABELS "cli;mission;interop" ENVIRONMENT "${mission_env}")
  # campaigns (issue 10): engines, shards, resume, failures, rerun, quantile statements
  set(campaign_env "${sim_env}")
  if(TITOP_HAVE_MPI)
    list(APPEND campaign_env "TITOP_HAVE_MPI=1")
  endif()
  if(TITOP_SANITIZE)
    list(APPEND campaign_env "TITOP_CAMPAIGN_SMALL=1")
  endif()
  add_test(NAME cli.campaign COMMAND ${TITOP_SYSTEM_PYTHON} -m pytest -q -s -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_campaign.py)
  set_tests_properties(cli.campaign PROPERTIES LABELS "cli;campaign;interop" ENVIRONMENT "${campaign_env}")
  # issue 9's verification campaign: the SPCM nominal and 50 dispersed missions, an hour on two
  # cores: label `long`, left out of scripts/run_tests.sh (ctest -LE long); ctest -L long runs it
  add_test(NAME mission.spcm_campaign COMMAND ${TITOP_SYSTEM_PYTHON} -m pytest -q -s -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_spcm_campaign.py)
  set_tests_properties(mission.spcm_campaign PROPERTIES LABELS "long;mission;campaign" TIMEOUT 14400
    ENVIRONMENT "${sim_env};TITOP_SPCM_CAMPAIGN_DIR=${CMAKE_BINARY_DIR}/spcm_campaign")
  add_test(NAME cli.octave COMMAND ${TITOP_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_octave.py
    $<TARGET_FILE:titop_cli> ${CMAKE_CURRENT_BINARY_DIR}/cli_octave)
  set_tests_properties(cli.octave PROPERTIES LABELS "cli;interop" SKIP_RETURN_CODE 77)
endif()

# fem: replay of the fuzz corpus (tests/fuzz/corpus/<reader>/) through each reader's fuzz entry
# point, without libFuzzer (any compiler): every input must return, with no crash.
foreach(fem_reader mtx hb op4 dmig f06)
  add_executable(fuzz_replay_${fem_reader} fuzz/replay.c fuzz/fuzz_${fem_reader}.c)
  target_link_libraries(fuzz_replay_${fem_reader} PRIVATE titop m)
  target_compile_options(fuzz_replay_${fem_reader} PRIVATE ${TITOP_WARN})
  add_test(NAME fem.fuzz_${fem_reader}
    COMMAND fuzz_replay_${fem_reader} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${fem_reader})
  set_tests_properties(fem.fuzz_${fem_reader} PROPERTIES LABELS "fem;fuzz")
endforeach()
