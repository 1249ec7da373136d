# The man page crossdyn.1: help2man on `crossdyn --help` and --version, with
# a COMMANDS section made of every command's own --help.
# -DCLI=program -DHELP2MAN=help2man -DOUT=crossdyn.1
set(cmds run check static case rerun converge sensor trajectory campaign
         compare sweep calibrate keys)
set(inc "[COMMANDS]\n")
foreach(c IN LISTS cmds)
  execute_process(COMMAND ${CLI} ${c} --help OUTPUT_VARIABLE txt
                  RESULT_VARIABLE rc ERROR_QUIET)
  if(NOT rc EQUAL 0)
    continue()
  endif()
  string(REPLACE "\\" "\\\\" txt "${txt}")
  string(REGEX REPLACE "\n([.'])" "\n\\\\&\\1" txt "${txt}")
  string(APPEND inc ".SS ${c}\n.nf\n${txt}.fi\n")
endforeach()
string(APPEND inc "[FILES]\n.I PREFIX/share/crossdyn/cases\nthe case files;\n"
       ".I PREFIX/share/crossdyn/postprocess\nthe figure scripts "
       "(or \\fB$CROSSDYN_POSTPROCESS\\fR).\n")
file(WRITE ${OUT}.h2m "${inc}")
execute_process(COMMAND ${HELP2MAN} --no-info --section=1
                  "--name=railway crossing dynamics and ballast settlement"
                  --include=${OUT}.h2m --output=${OUT} ${CLI}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "help2man failed (${rc})")
endif()
