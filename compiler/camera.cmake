# compiler/camera: px points and rings, the lens model, the tone curve, the plane mapping px <-> mm.
target_sources(scara_compiler PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/camera/lens.cpp
  ${CMAKE_CURRENT_LIST_DIR}/camera/plane_mapping.cpp
  ${CMAKE_CURRENT_LIST_DIR}/camera/tone_curve.cpp)
