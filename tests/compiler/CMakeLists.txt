# Each stage owns its test folder.
foreach(dir vision toolpath planning cli verify calibration)
  add_subdirectory(${dir})
endforeach()
