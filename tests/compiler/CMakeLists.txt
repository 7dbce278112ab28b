# Each stage owns its test folder.
foreach(dir vision outline toolpath planning cli verify calibration)
  add_subdirectory(${dir})
endforeach()
