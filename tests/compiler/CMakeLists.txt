# Each stage owns its test folder.
foreach(dir vision outline planning cli verify calibration)
  add_subdirectory(${dir})
endforeach()
