# The tools, in one place: each main is a few lines around its run_<tool> function, which lives in
# the library of the stage it drives. Every tool lands in build/bin/.
add_library(scara_tool_main STATIC tool_main.cpp)
target_link_libraries(scara_tool_main PUBLIC scara::formats scara::base PRIVATE scara_warnings)
target_include_directories(scara_tool_main PUBLIC ${PROJECT_SOURCE_DIR})

function(scara_tool name main)
  add_executable(${name} ${main})
  target_link_libraries(${name} PRIVATE scara_tool_main ${ARGN} scara_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endfunction()

scara_tool(scara-robot scara_robot_main.cpp scara_robot_cli)
scara_tool(scara-exec scara_exec_main.cpp scara_exec_cli)
scara_tool(scara-sim scara_sim_main.cpp scara::sim)
if(SCARA_BUILD_COMPILER)
  scara_tool(scara-cc scara_cc_main.cpp scara::compiler)
  scara_tool(scara-prog scara_prog_main.cpp scara_prog_objects)
  scara_tool(scara-verify scara_verify_main.cpp scara::compiler)
  scara_tool(scara-calib scara_calib_main.cpp scara::compiler)
endif()
