# Tests of the executor, one folder per library folder; the pty tests run the simulator and the
# executor over a real openpty. exec_fixture.hpp, exec_process.hpp and exec_checks.hpp are the
# kit they share: a simulated arm, scara-exec as a child process, the checks of a stopped run.
function(scara_executor_tests name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE scara_exec_cli scara::executor scara::sim GTest::gtest_main scara_warnings)
  target_compile_definitions(${name} PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples"
    SCARA_EXEC_PATH="$<TARGET_FILE:scara-exec>" SCARA_SIM_PATH="$<TARGET_FILE:scara-sim>")
  add_dependencies(${name} scara-exec scara-sim)
endfunction()
scara_executor_tests(executor_tests
  cli/run_scara_exec_test.cpp
  dynamixel/control_table_test.cpp
  dynamixel/protocol1_test.cpp
  dynamixel/protocol2_test.cpp
  dynamixel/serial_port_test.cpp
  run/exec_catch_up_test.cpp
  run/exec_cli_test.cpp
  run/exec_fault_test.cpp
  run/exec_stall_test.cpp
  run/exec_stream_test.cpp
  run/joint_move_test.cpp
  run/run_log_test.cpp
  sim/protocol1_servo_test.cpp
  sim/protocol2_servo_test.cpp
  sim/sim_faults_test.cpp
  sim/sim_pty_test.cpp)
scara_executor_tests(executor_setup_tests
  setup/exec_setup_cli_test.cpp
  setup/exec_setup_test.cpp
  setup/exec_setup_protocol2_test.cpp)
# One streaming run over a pty at a time (RESOURCE_LOCK scara_pty): two simulated buses and
# their executors would race for the cores at 10 ms periods. A set-up test only scans and
# writes, at generous reply allowances (a reply that comes late makes a scan repeat patiently),
# on a simulator and pty of its own with files named by its process: no lock, so it runs beside
# any other test, set-up or streaming (ctest -j2). A parallel build can still stall a pty long
# enough to look like a silent servo: run the suite on a quiet machine.
# COST: the pty chains and the longest set-up tests are the suite's longest path, so ctest starts
# them first even without the timings of an earlier run (a fresh clone).
gtest_discover_tests(executor_tests PROPERTIES RESOURCE_LOCK scara_pty COST 20)
gtest_discover_tests(executor_setup_tests PROPERTIES COST 40)

# Streaming benchmark (prints figures); ctest runs it only for 2 s to keep it building and working.
add_executable(exec_bench run/exec_bench.cpp)
target_include_directories(exec_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(exec_bench PRIVATE scara::executor scara::sim scara_warnings)
target_compile_definitions(exec_bench PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
add_test(NAME exec_bench_short COMMAND exec_bench --duration 2 --failed-reads 5)
set_tests_properties(exec_bench_short PROPERTIES RESOURCE_LOCK scara_pty)

# Soak bench: fault-free runs beside a CPU hog, every stop counted (prints figures; not a test).
add_executable(exec_soak run/exec_soak.cpp)
target_include_directories(exec_soak PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(exec_soak PRIVATE scara::executor scara::sim scara_warnings)
target_compile_definitions(exec_soak PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
