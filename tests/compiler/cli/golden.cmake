# One golden test: compile a sample photo with the real scara-cc and compare byte for byte with
# samples/golden/NAME.jprog; on a mismatch print the `scara-prog diff` summary and fail.
# With UPDATE=1 (or the environment variable UPDATE_GOLDEN=1) the golden file is rewritten instead.
#   cmake -DSCARA_CC=… -DSCARA_PROG=… -DSAMPLES=… -DNAME=… -DPHOTO=… -DCALIB=… -DOPTIONS="…"
#         -DOUT_DIR=… [-DROBOT=robot/scara.yaml] [-DUPDATE=1] -P golden.cmake
foreach(var SCARA_CC SCARA_PROG SAMPLES NAME PHOTO CALIB OUT_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "golden.cmake: ${var} is not set")
  endif()
endforeach()
if(NOT DEFINED ROBOT)
  set(ROBOT robot/scara.yaml)
endif()
separate_arguments(option_list UNIX_COMMAND "${OPTIONS}")
set(golden "${SAMPLES}/golden/${NAME}.jprog")
if(DEFINED GOLDEN_FILE)  # a test of this script compares against another file, never updating it
  set(golden "${GOLDEN_FILE}")
endif()
set(out "${OUT_DIR}/${NAME}.jprog")
file(MAKE_DIRECTORY "${OUT_DIR}")
# The note says how the file was made, with paths relative to the repository (no absolute paths).
set(how "scara-cc samples/${PHOTO} --robot samples/${ROBOT} --calib samples/${CALIB}")
if(NOT "${OPTIONS}" STREQUAL "")
  string(APPEND how " ${OPTIONS}")
endif()
set(note "golden ${NAME}: ${how} - regenerate all goldens with UPDATE_GOLDEN=1 ctest -R golden (see samples/golden/README.md)")
execute_process(
  COMMAND "${SCARA_CC}" "${SAMPLES}/${PHOTO}" -o "${out}" --robot "${SAMPLES}/${ROBOT}"
          --calib "${SAMPLES}/${CALIB}" ${option_list} --note "${note}"
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "golden ${NAME}: scara-cc failed with exit code ${rc}:\n${err}")
endif()
if((UPDATE OR "$ENV{UPDATE_GOLDEN}") AND NOT DEFINED GOLDEN_FILE)
  file(COPY_FILE "${out}" "${golden}")
  message(STATUS "golden ${NAME}: updated ${golden}")
  return()
endif()
if(NOT EXISTS "${golden}")
  message(FATAL_ERROR "golden ${NAME}: ${golden} is missing; create it with UPDATE_GOLDEN=1 ctest -R golden")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" -E compare_files "${golden}" "${out}" RESULT_VARIABLE differs)
if(NOT differs EQUAL 0)
  execute_process(COMMAND "${SCARA_PROG}" diff "${golden}" "${out}" --robot "${SAMPLES}/${ROBOT}"
                  OUTPUT_VARIABLE diff ERROR_VARIABLE diff_err)
  message(FATAL_ERROR "golden ${NAME}: ${out} differs from ${golden}\n"
                      "scara-prog diff (golden -> now):\n${diff}${diff_err}"
                      "If the change is intended: UPDATE_GOLDEN=1 ctest -R golden, and review the diff in git.")
endif()
message(STATUS "golden ${NAME}: identical")
