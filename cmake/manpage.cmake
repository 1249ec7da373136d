# The man page crossdyn.1: help2man on `crossdyn --help` and --version, with
# a COMMANDS section made of every command's own --help, EXAMPLES, FILES
# and SEE ALSO.
# -DCLI=program -DHELP2MAN=help2man -DOUT=crossdyn.1
set(cmds run check static case rerun converge sensor trajectory campaign
         compare sweep calibrate predict keys)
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
string(APPEND inc "[EXAMPLES]\n"
  ".nf\n"
  "crossdyn run                          # the embedded default case\n"
  "crossdyn run cases/paper-consistent.ini -o paper.h5 --stats\n"
  "crossdyn run --set vehicle.speed=\"160 km/h\" --set track.dx=\"5 mm\"\n"
  "crossdyn check cases/straight.ini     # validate, print SI values\n"
  "crossdyn case paper.h5                # the resolved case of a file\n"
  "crossdyn rerun paper.h5 -o again.h5   # the same run from the file alone\n"
  "crossdyn run --set longterm.cycles=2e6 -o life.h5   # a lifecycle\n"
  "crossdyn run --set longterm.cycles=4e6 --restart life.h5\n"
  "crossdyn sensor life.h5 --cycle 1e6 -o rec.h5\n"
  "crossdyn trajectory rec.h5 -o traj.h5\n"
  "crossdyn campaign traj-*.h5 -o camp.h5 --compare life.h5\n"
  "crossdyn calibrate CASE.ini camp.h5 --fit settlement.plastic_constant -o fit.h5\n"
  "crossdyn predict fit.h5 --limit nose_settlement=\"12 mm\" -o pred.h5\n"
  "crossdyn sweep cases/sweeps/speed.ini -o speed\n"
  ".fi\n")
string(APPEND inc "[SEE ALSO]\n"
  "\\fBh5dump\\fR(1), \\fBncdump\\fR(1), \\fBmpirun\\fR(1), "
  "\\fBsbatch\\fR(1).\n"
  ".PP\n"
  "The documentation in the source tree's "
  "README.md and docs/: cases.md (every case key), output.md (the HDF5 "
  "layout), model.md, longterm.md, measurements.md, campaign.md, "
  "calibration.md, sweeps.md.\n")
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
# help2man makes a command whose description starts on the next line of
# `crossdyn --help` ("  rerun FILE -o NEW" then an indented sentence) two
# .IP paragraphs, out of line with the .TP ones before it: join each such
# name and its description into one .TP, in the commands list only
file(READ ${OUT} man)
string(FIND "${man}" ".SS \"commands:\"" a)
string(FIND "${man}" ".SS \"options" b)
if(a GREATER -1 AND b GREATER a)
  math(EXPR n "${b} - ${a}")
  string(SUBSTRING "${man}" 0 ${a} head)
  string(SUBSTRING "${man}" ${a} ${n} list)
  string(SUBSTRING "${man}" ${b} -1 tail)
  string(REGEX REPLACE "\n\\.IP\n([^\n]*)\n\\.IP\n" "\n.TP\n\\1\n" list
         "${list}")
  file(WRITE ${OUT} "${head}${list}${tail}")
endif()
