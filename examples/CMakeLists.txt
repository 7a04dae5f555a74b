# Examples: each checks its own answer and exits non-zero on a mismatch (STYLE C8).
function(titop_add_example module name)
  add_executable(${name} ${module}/${name}.c)
  target_link_libraries(${name} PRIVATE titop m)
  target_compile_options(${name} PRIVATE ${TITOP_WARN})
  add_test(NAME example.${name} COMMAND ${name})
  set_tests_properties(example.${name} PROPERTIES LABELS example ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
endfunction()

titop_add_example(lft lft_two_body)
titop_add_example(assembly spacecraft_tree)
titop_add_example(c spcm_build)
target_compile_definitions(spcm_build PRIVATE TITOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# A user controller for `titop sim --controller` (titop/controller.h): a shared module that does
# not link with libtitop; checked by tests/cli/test_cli_sim.py and tests/python/test_sim.py.
add_library(pd_controller MODULE c/pd_controller.c)
target_include_directories(pd_controller PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_compile_options(pd_controller PRIVATE ${TITOP_WARN} -fvisibility=hidden)
target_link_libraries(pd_controller PRIVATE m)
set_target_properties(pd_controller PROPERTIES PREFIX "")

# The Python example (the binding on Debian's interpreter, matplotlib): PNGs in the build tree.
find_program(TITOP_EXAMPLE_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(TITOP_EXAMPLE_PYTHON)
  set(ex_env "TITOP_LIB=$<TARGET_FILE:titop>;OPENBLAS_NUM_THREADS=1;MPLBACKEND=Agg")
  if(TITOP_SANITIZE)
    execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE ex_asan
      OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND ex_env "LD_PRELOAD=${ex_asan}" "ASAN_OPTIONS=detect_leaks=0")
  endif()
  add_test(NAME example.spcm_sigma COMMAND ${TITOP_EXAMPLE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/spcm_sigma.py
    ${CMAKE_CURRENT_BINARY_DIR}/python_out)
  set_tests_properties(example.spcm_sigma PROPERTIES LABELS "example;python" ENVIRONMENT "${ex_env}")
endif()
