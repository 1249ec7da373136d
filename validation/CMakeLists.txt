# Validation studies (label "validation"); heavy ones also carry "slow".
# Each study is a C program that runs the solver(s), compares with a closed
# form implemented in xdval.c (never inside the solver), writes
# ${CMAKE_BINARY_DIR}/validation/<study>/report.md with CSV and PNG files, and
# exits nonzero when a stated tolerance is missed. Copies of the reports are
# committed in validation/reports/<study>/.
add_library(xdval STATIC xdval.c)
target_include_directories(xdval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(xdval PRIVATE ${XD_WARNINGS})
target_compile_definitions(xdval PUBLIC _POSIX_C_SOURCE=200809L)
target_link_libraries(xdval PUBLIC crossdyn_static m)

# name  labels  timeout (s)
set(XD_VALIDATION_STUDIES
  "moving_force\;validation slow\;600"
  "ss_beam\;validation\;300"
  "hetenyi_ida\;validation\;300"
  "ida_vs_newmark\;validation slow\;3600"
  "longterm_jumps\;validation slow\;1800"
  "longterm_grid\;validation slow\;3600"
  "longterm_straight\;validation\;300"
  "measure_roundtrip\;validation\;600"
  "graded_mesh\;validation\;900")
foreach(entry ${XD_VALIDATION_STUDIES})
  list(GET entry 0 name)
  list(GET entry 1 labels)
  list(GET entry 2 timeout)
  separate_arguments(labels)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.c)
    continue()
  endif()
  # the executable is validate_<study>: validation/<study>/ is its output
  set(exe validate_${name})
  add_executable(${exe} ${name}.c)
  target_compile_options(${exe} PRIVATE ${XD_WARNINGS})
  target_compile_definitions(${exe} PRIVATE
    XD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    XD_VALIDATION_DIR="${CMAKE_BINARY_DIR}/validation/${name}")
  target_link_libraries(${exe} PRIVATE xdval)
  add_test(NAME validation_${name}
           COMMAND ${exe} ${CMAKE_BINARY_DIR}/validation/${name})
  set_tests_properties(validation_${name} PROPERTIES LABELS "${labels}"
                       TIMEOUT ${timeout})
endforeach()

# The trajectory chain on closed-form records (issue #9, docs/trajectory.md);
# it reads the private filter header (src/measure/filter_impl.h) for the
# design study.
add_executable(validate_trajectory_closed_form trajectory_closed_form.c)
target_compile_options(validate_trajectory_closed_form PRIVATE ${XD_WARNINGS})
target_include_directories(validate_trajectory_closed_form PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_compile_definitions(validate_trajectory_closed_form PRIVATE
  XD_VALIDATION_DIR="${CMAKE_BINARY_DIR}/validation/trajectory_closed_form")
target_link_libraries(validate_trajectory_closed_form PRIVATE xdval)
add_test(NAME validation_trajectory_closed_form
         COMMAND validate_trajectory_closed_form
                 ${CMAKE_BINARY_DIR}/validation/trajectory_closed_form)
set_tests_properties(validation_trajectory_closed_form PROPERTIES
                     LABELS validation TIMEOUT 300)

# The campaign round trip (a Python driver of the crossdyn program): an IDA
# lifecycle, five synthetic campaigns, campaign --compare (about 8 minutes).
add_test(NAME validation_campaign_roundtrip
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/campaign_roundtrip.py
                 $<TARGET_FILE:crossdyn_cli> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/validation/campaign_roundtrip)
set_tests_properties(validation_campaign_roundtrip PROPERTIES
                     LABELS "validation;slow" TIMEOUT 3600)

# Table 5 and section 4 of the paper through the measurement chain: the
# default case's lifecycle with the laws paper and paper-gradual, campaigns of
# 4 sensor runs, four readings of each quantity (issue #23 item 5; about 6
# minutes).
add_test(NAME validation_table5_chain
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/table5_chain.py
                 $<TARGET_FILE:crossdyn_cli>
                 ${CMAKE_BINARY_DIR}/validation/table5_chain)
set_tests_properties(validation_table5_chain PROPERTIES
                     LABELS "validation;slow" TIMEOUT 3600)

# crossdyn compare reproduces the work-precision figures of
# docs/convergence.md from the command line (IDA reference: ~40 s).
add_test(NAME validation_compare_workprecision
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/compare_workprecision.py
                 $<TARGET_FILE:crossdyn_cli> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/validation/compare_workprecision)
set_tests_properties(validation_compare_workprecision PROPERTIES
                     LABELS "validation;slow" TIMEOUT 1800)

# Exact envelopes (issue #10): the support-load envelope of ida and cvode
# Hertz passes converging in dx at default settings (about 2 minutes).
add_test(NAME validation_envelope_convergence
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/envelope_convergence.py
                 $<TARGET_FILE:crossdyn_cli>
                 ${CMAKE_BINARY_DIR}/validation/envelope_convergence)
set_tests_properties(validation_envelope_convergence PROPERTIES
                     LABELS "validation;slow" TIMEOUT 3600)

# The settlement laws on the paper-consistent lifecycle (issue #11 item 4,
# docs/settlement.md): six lifecycles, Table 5 readings, closed-form
# checks (about 4 minutes).
add_test(NAME validation_settlement_laws
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/settlement_laws.py
                 $<TARGET_FILE:crossdyn_cli> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/validation/settlement_laws)
set_tests_properties(validation_settlement_laws PROPERTIES
                     LABELS "validation;slow" TIMEOUT 3600)

# Calibration and prediction (issue #13, validation/calibration.py,
# docs/calibration.md): recovery of two settlement constants from synthetic
# campaigns, with sensor noise, identifiability, the prediction's band
# (label slow; about two hours on 2 cores, part D on five seeds).
add_test(NAME validation_calibration
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/calibration.py
                 $<TARGET_FILE:crossdyn_cli>
                 ${CMAKE_BINARY_DIR}/validation/calibration
                 --seeds-d 1-5 --jobs 2)
set_tests_properties(validation_calibration PROPERTIES
                     LABELS "validation;slow" TIMEOUT 14400)

# the graded mesh's lifecycle comparison (issue #22, part G): slow
if(TARGET validate_graded_mesh)
  add_test(NAME validation_graded_lifecycle
           COMMAND validate_graded_mesh ${CMAKE_BINARY_DIR}/validation/graded_mesh
                   --lifecycle)
  set_tests_properties(validation_graded_lifecycle PROPERTIES
                       LABELS "validation;slow" TIMEOUT 1800)
endif()

# The hanging sleeper's signature (issue #25 item 6): the default case over a
# 6 m void on the tensionless bed against the bilateral bed, through the
# virtual sensor and the trajectory (validation/void_signature.py; ~20 s).
add_test(NAME validation_void_signature
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/void_signature.py
                 $<TARGET_FILE:crossdyn_cli>
                 ${CMAKE_BINARY_DIR}/validation/void_signature)
set_tests_properties(validation_void_signature PROPERTIES
                     LABELS validation TIMEOUT 900)
