# scara::base: what every library and tool uses and is not the robot's: Expected, the exit codes,
# numbers as text, YAML documents, SHA-256, the argument checks and the out-of-memory guard.
add_library(scara_base STATIC
  number_text.cpp
  out_of_memory.cpp
  sha256.cpp
  yaml_document.cpp)
add_library(scara::base ALIAS scara_base)
target_include_directories(scara_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(scara_base
  PUBLIC yaml-cpp
  PRIVATE OpenSSL::Crypto scara_warnings)
target_compile_features(scara_base PUBLIC cxx_std_20)
