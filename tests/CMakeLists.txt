# Each C test is one executable asserting numbers; shell tests drive the CLI.
function(hertz_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE hertz_core)
  target_compile_definitions(${name} PRIVATE HZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}" _DEFAULT_SOURCE)
  target_include_directories(${name} PRIVATE ${HERTZ_ENGINE_PRIVATE_INCLUDES} ${PROJECT_SOURCE_DIR}/elements)
  add_test(NAME ${name} COMMAND ${name})
endfunction()

hertz_test(test_linear)
hertz_test(test_linear_budget)
hertz_test(test_analysis)
hertz_test(test_sweep_axes)
hertz_test(test_metadata)

add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:hertz> ${PROJECT_SOURCE_DIR})
hertz_test(test_jacobian)
hertz_test(test_ball_bearing)
hertz_test(test_gear_mesh)
hertz_test(test_gearbox)
hertz_test(test_two_stage)
hertz_test(test_pin)
hertz_test(test_planetary)
target_link_libraries(test_gearbox PRIVATE Threads::Threads)
add_test(NAME sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:hertz> ${PROJECT_SOURCE_DIR})
add_test(NAME plugins COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plugin_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
add_test(NAME element_includes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/element_includes.sh ${PROJECT_SOURCE_DIR})
hertz_test(test_linsol)
target_include_directories(test_linsol PRIVATE ${SUNDIALS_INCLUDE_DIR} ${KLU_INCLUDE_DIR})
hertz_test(test_nvector)
target_include_directories(test_nvector PRIVATE ${SUNDIALS_INCLUDE_DIR})
hertz_test(test_element_states)
hertz_test(test_warnings)
hertz_test(test_solvers)
hertz_test(test_noalloc)
if(HERTZ_SANITIZE) # ASan owns malloc: count hertz's own calls through the linker
  target_link_options(test_noalloc PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
endif()
add_test(NAME bench_quick COMMAND ${PROJECT_SOURCE_DIR}/bench/run --quick --build ${PROJECT_BINARY_DIR} --out ${PROJECT_BINARY_DIR}/bench-results)
add_test(NAME dataset COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dataset_test.sh $<TARGET_FILE:hertz> ${PROJECT_SOURCE_DIR})
# the dataset API from C: the embedding example, built here, against hertz sweep
add_executable(embed_dataset ${PROJECT_SOURCE_DIR}/examples/embed/dataset.c)
target_link_libraries(embed_dataset PRIVATE hertz_core)
add_test(NAME embed_dataset COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/embed_dataset_test.sh $<TARGET_FILE:embed_dataset>
         $<TARGET_FILE:hertz> ${PROJECT_SOURCE_DIR})
add_test(NAME hostile COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile_test.sh $<TARGET_FILE:hertz> ${PROJECT_SOURCE_DIR})
add_test(NAME sandbox COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sandbox_test.sh $<TARGET_FILE:hertz> ${PROJECT_SOURCE_DIR})
if(HERTZ_FUZZ) # clang's libFuzzer harnesses: make fuzz
  add_subdirectory(fuzz)
endif()
hertz_test(test_modes)
hertz_test(test_roller_bearing)
if(HERTZ_SANITIZE) # ASan owns malloc: count hertz's own calls through the linker
  target_link_options(test_roller_bearing PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
endif()
hertz_test(test_slip)
hertz_test(test_measure)
hertz_test(test_shaft_rate)
hertz_test(test_accelerometer)
hertz_test(test_recovery)
add_test(NAME sim_to_real_smoke COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sim_to_real_smoke.sh $<TARGET_FILE:hertz> ${PROJECT_SOURCE_DIR})
add_test(NAME measure_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/measure_cli_test.sh $<TARGET_FILE:hertz> ${PROJECT_SOURCE_DIR})
# The Python package: built into the build tree (as `make python` does), then its pytest suite.
# Not under the sanitizers: the interpreter does not load an ASan-instrumented extension.
find_program(HERTZ_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(HERTZ_PYTHON python3)
if(HERTZ_PYTHON AND NOT HERTZ_SANITIZE)
  add_test(NAME python_build
           COMMAND ${CMAKE_COMMAND} -E env HERTZ_BUILD_DIR=${PROJECT_BINARY_DIR}
                   ${HERTZ_PYTHON} setup.py -q build --build-base ${PROJECT_BINARY_DIR}/python-build
                   --build-lib ${PROJECT_BINARY_DIR}/python
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/python)
  set_tests_properties(python_build PROPERTIES FIXTURES_SETUP hertz_python)
  # pytest exits 5 when it collects nothing: ctest counts any non-zero status as a failure
  add_test(NAME python
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
                   HERTZ_CLI=$<TARGET_FILE:hertz> HERTZ_MIN_TESTS=20
                   ${HERTZ_PYTHON} -m pytest -q -rs -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python PROPERTIES FIXTURES_REQUIRED hertz_python)
endif()
# help texts, required-parameter marks and the defaults the docs state, against the program
if(HERTZ_PYTHON)
  add_test(NAME docs COMMAND ${HERTZ_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.py $<TARGET_FILE:hertz> ${PROJECT_SOURCE_DIR})
endif()
add_test(NAME lin_parker COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lin_parker_test.sh $<TARGET_FILE:hertz> ${PROJECT_SOURCE_DIR})
add_test(NAME linear_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/linear_cli_test.sh $<TARGET_FILE:hertz> ${PROJECT_SOURCE_DIR})
add_test(NAME cli_args COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_args_test.sh $<TARGET_FILE:hertz> ${PROJECT_SOURCE_DIR})
hertz_test(test_tables)
hertz_test(test_spec_build)
hertz_test(test_api_check)
# the figures' gnuplot path: the escaper, file names, the launcher and the script writers
hertz_test(test_gnuplot)
target_sources(test_gnuplot PRIVATE ${PROJECT_SOURCE_DIR}/cli/gnuplot.c ${PROJECT_SOURCE_DIR}/cli/figures.c)
target_include_directories(test_gnuplot PRIVATE ${PROJECT_SOURCE_DIR}/cli)
add_test(NAME figures COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/figures_test.sh $<TARGET_FILE:hertz> ${PROJECT_SOURCE_DIR})
hertz_test(test_channel_sources)
add_test(NAME sweep_models COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_models_test.sh $<TARGET_FILE:hertz> ${PROJECT_SOURCE_DIR})
add_test(NAME planetary_static COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/planetary_static_test.sh $<TARGET_FILE:hertz> ${PROJECT_SOURCE_DIR})
