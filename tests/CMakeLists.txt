# Each C test is one executable asserting numbers; shell tests drive the CLI.
function(hertz_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE hertz_core)
  target_compile_definitions(${name} PRIVATE HZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}" _DEFAULT_SOURCE)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/engine)
  add_test(NAME ${name} COMMAND ${name})
endfunction()

hertz_test(test_linear)

add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:hertz> ${PROJECT_SOURCE_DIR})
hertz_test(test_jacobian)
hertz_test(test_ball_bearing)
hertz_test(test_gear_mesh)
hertz_test(test_gearbox)
target_link_libraries(test_gearbox PRIVATE Threads::Threads)
add_test(NAME sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:hertz> ${PROJECT_SOURCE_DIR})
add_test(NAME plugins COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plugin_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
