# scara::executor: serial port, Protocol 1.0 codec, simulator, pre-flight, approach, streamer.
# Links robot and formats only (no OpenCV, no CGAL, no scara::geometry).
add_library(scara_executor STATIC
  bus.cpp
  control_table.cpp
  executor.cpp
  joint_move.cpp
  preflight.cpp
  preflight2.cpp
  protocol.cpp
  protocol2.cpp
  pty_sim.cpp
  realtime.cpp
  run_log.cpp
  sim_faults.cpp
  serial_port.cpp
  servo_sim.cpp
  servo_sim2.cpp
  setup_apply.cpp
  setup_bus.cpp
  setup_bus2.cpp
  setup_plan.cpp
  streamer.cpp)
add_library(scara::executor ALIAS scara_executor)
target_include_directories(scara_executor PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(scara_executor PUBLIC scara::robot scara::formats PRIVATE scara_warnings)
target_compile_features(scara_executor PUBLIC cxx_std_20)
find_package(Threads REQUIRED)
target_link_libraries(scara_executor PUBLIC Threads::Threads util)

add_executable(scara-exec scara_exec_main.cpp setup_cli.cpp)
target_link_libraries(scara-exec PRIVATE scara::executor Boost::program_options scara_warnings)
add_executable(scara-sim scara_sim_main.cpp)
target_link_libraries(scara-sim PRIVATE scara::executor Boost::program_options scara_warnings)
