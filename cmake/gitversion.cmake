# Writes OUT from IN with the git commit of SRC at BUILD time (not configure
# time), marked "-dirty" when the work tree differs from it, so that every
# output file names the code that made it. The file is only rewritten when
# the text changes (no needless relinks). Run by the xd_version target.
execute_process(COMMAND git rev-parse --short=12 HEAD
                WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE XD_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0 OR XD_GIT_COMMIT STREQUAL "")
  set(XD_GIT_COMMIT "unknown")
else()
  execute_process(COMMAND git diff --quiet HEAD --
                  WORKING_DIRECTORY ${SRC} RESULT_VARIABLE _dirty ERROR_QUIET)
  if(NOT _dirty EQUAL 0)
    set(XD_GIT_COMMIT "${XD_GIT_COMMIT}-dirty")
  endif()
endif()
configure_file(${IN} ${OUT}.tmp @ONLY)
execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different ${OUT}.tmp ${OUT})
file(REMOVE ${OUT}.tmp)
