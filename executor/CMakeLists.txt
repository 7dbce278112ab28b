# The executor's libraries, one a folder, dependencies one way:
#   scara::dynamixel  dynamixel/  bytes, serial port, protocol codecs, control tables, the bus
#   scara::executor   run/ setup/ pre-flight, approach, streaming, run log; setup's scan, plan, writes
#   scara::sim        sim/        simulated servos and chains, faults, the pty server
# scara::executor never links scara::sim: only scara-sim, scara-exec's --sim and the tests do.
# None links OpenCV, CGAL or scara::geometry.
find_package(Threads REQUIRED)

add_library(scara_dynamixel STATIC
  dynamixel/bus.cpp
  dynamixel/control_table.cpp
  dynamixel/packet_handler.cpp
  dynamixel/protocol1.cpp
  dynamixel/protocol2.cpp
  dynamixel/serial_port.cpp)
add_library(scara::dynamixel ALIAS scara_dynamixel)
target_include_directories(scara_dynamixel PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(scara_dynamixel PUBLIC scara::base scara::robot PRIVATE scara_warnings)
target_compile_features(scara_dynamixel PUBLIC cxx_std_20)

add_library(scara_executor STATIC
  run/executor.cpp
  run/exit_code.cpp
  run/joint_move.cpp
  run/preflight.cpp
  run/realtime.cpp
  run/run_log.cpp
  run/catch_up.cpp
  run/streamer.cpp
  setup/protocol2_setup_bus.cpp
  setup/setup_apply.cpp
  setup/setup_bus.cpp
  setup/setup_cli.cpp
  setup/setup_plan.cpp)
add_library(scara::executor ALIAS scara_executor)
target_link_libraries(scara_executor PUBLIC scara::dynamixel scara::robot scara::formats Threads::Threads
  PRIVATE Boost::program_options scara_warnings)

add_library(scara_sim STATIC
  sim/protocol1_servo.cpp
  sim/protocol2_servo.cpp
  sim/pty_sim.cpp
  sim/scara_sim.cpp
  sim/sim_faults.cpp
  sim/sim_servo.cpp)
add_library(scara::sim ALIAS scara_sim)
# scara::executor for RealtimeScope, the simulator thread's priority.
target_link_libraries(scara_sim PUBLIC scara::dynamixel scara::executor Threads::Threads util
  PRIVATE Boost::program_options scara_warnings)

# run_scara_exec: the run and `setup`, with --sim's simulator.
add_library(scara_exec_cli STATIC cli/scara_exec.cpp)
target_link_libraries(scara_exec_cli PUBLIC scara::executor scara::sim PRIVATE Boost::program_options scara_warnings)

