# Tests of scara::executor; the pty tests run the simulator and the executor over a real openpty.
add_executable(executor_tests
  control_table_test.cpp
  exec_cli_test.cpp
  exec_fault_test.cpp
  exec_setup_test.cpp
  exec_setup2_test.cpp
  exec_stall_test.cpp
  exec_stream_test.cpp
  joint_move_test.cpp
  protocol_test.cpp
  protocol2_test.cpp
  run_log_test.cpp
  serial_port_test.cpp
  servo_sim_test.cpp
  servo_sim2_test.cpp
  sim_faults_test.cpp
  sim_pty_test.cpp)
target_link_libraries(executor_tests PRIVATE scara::executor GTest::gtest_main scara_warnings)
target_compile_definitions(executor_tests PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples"
  SCARA_EXEC_PATH="$<TARGET_FILE:scara-exec>" SCARA_SIM_PATH="$<TARGET_FILE:scara-sim>")
add_dependencies(executor_tests scara-exec scara-sim)
# Alone on the machine: a pty has no priority of its own, and a parallel compile can stall it
# long enough to look like a silent servo.
gtest_discover_tests(executor_tests PROPERTIES RUN_SERIAL TRUE)

# Streaming benchmark (prints figures); ctest runs it only for 2 s to keep it building and working.
add_executable(exec_bench exec_bench.cpp)
target_link_libraries(exec_bench PRIVATE scara::executor scara_warnings)
target_compile_definitions(exec_bench PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
add_test(NAME exec_bench_short COMMAND exec_bench --duration 2 --failed-reads 5)
set_tests_properties(exec_bench_short PROPERTIES RUN_SERIAL TRUE)

# Soak bench: fault-free runs beside a CPU hog, every stop counted (prints figures; not a test).
add_executable(exec_soak exec_soak.cpp)
target_link_libraries(exec_soak PRIVATE scara::executor scara_warnings)
target_compile_definitions(exec_soak PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
