# One cmocka executable per module: tests/test_<module>.c, label "unit".
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
file(GLOB XD_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${XD_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${XD_WARNINGS})
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L
    XD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    XD_CLI_PATH="$<TARGET_FILE:crossdyn_cli>"
    XD_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}")
  target_link_libraries(${name} PRIVATE crossdyn_static PkgConfig::CMOCKA m)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS unit
    ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout")
endforeach()
# test_linsol sets up the band solver and KLU itself (vectors, CSC matrices)
if(TARGET test_linsol)
  target_link_libraries(test_linsol PRIVATE SUNDIALS::sunlinsolklu
                        SUNDIALS::sunmatrixsparse SUNDIALS::nvecserial)
endif()

# test_output reads its file back with the HDF5 C API (HL: dimension scales)
# and leaves test_output.h5 for tests/check_output.py (h5py, optional xarray).
if(TARGET test_output)
  target_link_libraries(test_output PRIVATE PkgConfig::HDF5 ${HDF5_HL_LIB})
  target_link_libraries(test_longterm PRIVATE PkgConfig::HDF5)
  target_link_libraries(test_record PRIVATE PkgConfig::HDF5)
  target_link_libraries(test_campaign PRIVATE PkgConfig::HDF5)
  set_tests_properties(test_output PROPERTIES FIXTURES_SETUP xd_output_file)
  add_test(NAME check_output
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_output.py
                   ${CMAKE_CURRENT_BINARY_DIR}/test_output.h5)
  set_tests_properties(check_output PROPERTIES LABELS unit
                       FIXTURES_REQUIRED xd_output_file)
endif()

# Reliability on valid input and under concurrent writers: the sensor at
# extreme resampling ratios, two writers of one file, two sweeps on one DIR
# (tests/test_reliability.py, h5py; issue #24; about 25 s, 4 min under
# the sanitizers).
add_test(NAME reliability
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_reliability.py
                 $<TARGET_FILE:crossdyn_cli>)
set_tests_properties(reliability PROPERTIES LABELS unit TIMEOUT 900)

# The sensor's measuring run: the lifecycle's row over it and the sensor's
# rerun against a plain pass over the same run on the same (unsettled) bed
# (tests/test_measuring_run.py, h5py; about 5 s).
add_test(NAME measuring_run
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_measuring_run.py
                 $<TARGET_FILE:crossdyn_cli> ${CMAKE_SOURCE_DIR})
set_tests_properties(measuring_run PROPERTIES LABELS unit TIMEOUT 300)

# The tensionless bed (docs/model.md B1-B5): crossdyn static against the
# continuum closed forms of validation/tensionless_closed_forms.py, the
# bilateral bed where nothing lifts, bad input (tests/test_tensionless.py;
# about 3 s), and the closed forms' own checks (about 4 s).
add_test(NAME tensionless
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_tensionless.py
                 $<TARGET_FILE:crossdyn_cli> ${CMAKE_SOURCE_DIR})
set_tests_properties(tensionless PROPERTIES LABELS unit TIMEOUT 300)
add_test(NAME tensionless_closed_forms
         COMMAND /usr/bin/python3
                 ${CMAKE_SOURCE_DIR}/validation/test_tensionless_closed_forms.py)
set_tests_properties(tensionless_closed_forms PROPERTIES LABELS unit
                     TIMEOUT 300)

# A run rebuilt from its file alone (crossdyn case, crossdyn rerun) and a
# --restart that checks the case (tests/test_reproduce.py, h5py).
add_test(NAME reproduce
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_reproduce.py
                 $<TARGET_FILE:crossdyn_cli> ${CMAKE_SOURCE_DIR})
set_tests_properties(reproduce PROPERTIES LABELS validation TIMEOUT 600)

# crossdyn compare from the command line: CSV round trip, probes,
# tolerance exit codes (tests/test_compare.py, h5py).
add_test(NAME compare_cli
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_compare.py
                 $<TARGET_FILE:crossdyn_cli> ${CMAKE_SOURCE_DIR})
set_tests_properties(compare_cli PROPERTIES LABELS unit TIMEOUT 300)

# The model's range of validity (issue #24 item 5): each reproducer warns and
# flags model_range (or exits 3 beyond the ballast layer), the default pass
# and a normal lifecycle do neither (tests/test_validity.py, h5py).
add_test(NAME validity
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_validity.py
                 $<TARGET_FILE:crossdyn_cli> ${CMAKE_SOURCE_DIR})
set_tests_properties(validity PROPERTIES LABELS unit TIMEOUT 300)

# Every label the code and the docs cite (S1-S7, G1-G4, K1-K8, L1-L7, eq. (n),
# anchor n) is defined in docs/model-notes.md, its map names functions and
# tests that exist, and no file names a path of this machine
# (tests/test_labels.py; no build products needed).
add_test(NAME labels
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_labels.py
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(labels PROPERTIES LABELS unit TIMEOUT 120)

# Fault tests of the crossdyn program (tests/faults/README.md): bad input
# (exit 2, one message, nothing written) and faults (full and read-only
# disk, SIGKILL/SIGINT/SIGTERM and --restart, solver failure, no NaN/inf in
# the outputs). Debian's /usr/bin/python3 (h5py, numpy); the mount checks
# need root (they SKIP otherwise). faults runs alone: it times signals.
add_test(NAME faults_bad_inputs
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/faults/bad_inputs.py
                 $<TARGET_FILE:crossdyn_cli> ${CMAKE_SOURCE_DIR})
set_tests_properties(faults_bad_inputs PROPERTIES LABELS validation TIMEOUT 900)
add_test(NAME faults
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/faults/faults.py
                 $<TARGET_FILE:crossdyn_cli> ${CMAKE_SOURCE_DIR})
set_tests_properties(faults PROPERTIES LABELS validation TIMEOUT 900 RUN_SERIAL TRUE)
# The HDF5 readers against mutated inputs (tests/faults/mutate.py: truncation,
# byte flips, h5py edits of dtype, rank, size, NaN, missing objects): 48
# mutants in the unit run (about 10 s), 320 in the slow one.
add_test(NAME faults_mutate
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/faults/mutate.py
                 $<TARGET_FILE:crossdyn_cli> ${CMAKE_SOURCE_DIR} --count 48)
set_tests_properties(faults_mutate PROPERTIES LABELS unit TIMEOUT 300)
add_test(NAME faults_mutate_slow
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/faults/mutate.py
                 $<TARGET_FILE:crossdyn_cli> ${CMAKE_SOURCE_DIR} --count 320
                 --seed 99)
set_tests_properties(faults_mutate_slow PROPERTIES LABELS slow TIMEOUT 1800)

# crossdyn sweep from the command line: serial and `mpirun -n 2` runs of a
# tiny sweep compared file by file, restart, --case, --index, SIGINT and a
# killed rank (tests/test_sweep.py, h5py). Not under the sanitizers (label
# validation): Open MPI's own allocations would count as leaks there.
add_test(NAME sweep_cli
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep.py
                 $<TARGET_FILE:crossdyn_cli> ${CMAKE_SOURCE_DIR} "${XD_MPIEXEC}")
set_tests_properties(sweep_cli PROPERTIES LABELS validation TIMEOUT 900
                     PROCESSORS 2)

# crossdyn calibrate and predict from the command line: the chain exact at
# the truth, predict's crossing and band against its run files, the figure,
# bad input (tests/test_calibrate_cli.py, h5py; about 30 s).
add_test(NAME calibrate_cli
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_calibrate_cli.py
                 $<TARGET_FILE:crossdyn_cli> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/calibrate_cli "${XD_MPIEXEC}")
set_tests_properties(calibrate_cli PROPERTIES LABELS validation TIMEOUT 600
                     PROCESSORS 2)

# Heavy sweep studies (label slow): the speed sweep against the sensitivity
# table of docs/reproduction.md, and the Slurm templates on a single-node
# Slurm the test starts and stops itself (scripts/slurm/local-slurm.sh).
add_test(NAME sweep_speed
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_speed.py
                 $<TARGET_FILE:crossdyn_cli> ${CMAKE_SOURCE_DIR} "${XD_MPIEXEC}")
set_tests_properties(sweep_speed PROPERTIES LABELS slow TIMEOUT 3600
                     PROCESSORS 2)
add_test(NAME sweep_slurm
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_slurm.py
                 $<TARGET_FILE:crossdyn_cli> ${CMAKE_SOURCE_DIR} "${XD_MPIEXEC}")
set_tests_properties(sweep_slurm PROPERTIES LABELS slow TIMEOUT 1800
                     PROCESSORS 2 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)

# The install (issue #14 item 4): `cmake --install` into a fresh prefix,
# the installed program, cases and scripts from there, a downstream CMake
# project and a downstream pkg-config build, the man page and the bash
# completion (tests/test_install.sh, about 10 s); and libcrossdyn.so
# exporting exactly the XD_API declarations (tests/test_exports.py, nm).
# Not under the sanitizers: a downstream program would need their runtime.
if(NOT CROSSDYN_SANITIZE)
  add_test(NAME install
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh
                   ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} ${CMAKE_COMMAND})
  set_tests_properties(install PROPERTIES LABELS unit TIMEOUT 300)
  add_test(NAME exports
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_exports.py
                   $<TARGET_FILE:crossdyn> ${CMAKE_SOURCE_DIR})
  set_tests_properties(exports PROPERTIES LABELS unit TIMEOUT 60)
endif()

# CF/netCDF readers on every kind of output (ncdump, xarray netcdf4 and
# h5netcdf; docs/output.md) and the crossdyn Python package (pip install
# --target, crossdyn.open, the figures; docs/python.md).
add_test(NAME netcdf
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_netcdf.py
                 $<TARGET_FILE:crossdyn_cli> ${CMAKE_CURRENT_BINARY_DIR}/netcdf)
# label validation, not unit: both run a calibration and a prediction
# (lifecycles), which under the sanitizers' Debug build took over 300 s
# and 355 s; the test command's sanitizer pass runs the unit label only
set_tests_properties(netcdf PROPERTIES LABELS validation TIMEOUT 300)
add_test(NAME python_package
         COMMAND /usr/bin/python3
                 ${CMAKE_SOURCE_DIR}/python/tests/test_package.py
                 $<TARGET_FILE:crossdyn_cli> ${CMAKE_CURRENT_BINARY_DIR}/pypkg)
set_tests_properties(python_package PROPERTIES LABELS validation TIMEOUT 600)
# The documented install (docs/python.md, README): its lines verbatim in a
# fresh venv with the system site packages, then import crossdyn from the
# venv and crossdyn.open a pass of the CLI (fails without python3-venv).
add_test(NAME python_install
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_python_install.py
                 ${CMAKE_SOURCE_DIR} $<TARGET_FILE:crossdyn_cli>
                 ${CMAKE_CURRENT_BINARY_DIR}/pyinstall)
set_tests_properties(python_install PROPERTIES LABELS unit TIMEOUT 300)
# The XDMF sidecars in ParaView's reader and renderer (pvpython under
# xvfb-run; scripts/test.sh installs both with install-deps.sh --paraview;
# skipped, exit 77, when either is absent: docs/output.md).
add_test(NAME paraview
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_paraview.py
                 $<TARGET_FILE:crossdyn_cli> ${CMAKE_CURRENT_BINARY_DIR}/paraview)
set_tests_properties(paraview PROPERTIES LABELS validation TIMEOUT 900
                     SKIP_RETURN_CODE 77)

# The bash completion (scripts/bash-completion/crossdyn): COMPREPLY for
# --set KEY=VALUE with '=' in COMP_WORDBREAKS, --fit lists, predict, *.ini
# for a CASE; with bash-completion's _init_completion too when installed.
add_test(NAME completion
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_completion.sh
                 ${CMAKE_SOURCE_DIR}/scripts/bash-completion/crossdyn
                 $<TARGET_FILE:crossdyn_cli>
                 ${CMAKE_CURRENT_BINARY_DIR}/completion)
set_tests_properties(completion PROPERTIES LABELS unit TIMEOUT 60)

# Every documented command runs (issue #28 item 1): the fenced shell blocks
# of README.md and docs/*.md, file by file in a scratch copy of the tracked
# tree, failing on the first command that fails, writes a tracked file or
# overwrites an earlier command's file (tests/test_doc_commands.py; 73 s on
# the loaded 2-core machine). The blocks marked `<!-- doc-test: slow -->`
# (lifecycles, sweeps, studies, the fuzz run: about 46 min) run in
# doc_commands_slow. Not under the sanitizers (label validation): the docs'
# commands are the plain build's.
add_test(NAME doc_commands
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_doc_commands.py
                 $<TARGET_FILE:crossdyn_cli> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/doc_commands)
set_tests_properties(doc_commands PROPERTIES LABELS validation TIMEOUT 600)
add_test(NAME doc_commands_slow
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_doc_commands.py
                 $<TARGET_FILE:crossdyn_cli> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/doc_commands_slow --slow)
set_tests_properties(doc_commands_slow PROPERTIES LABELS slow TIMEOUT 10800
                     PROCESSORS 2 RUN_SERIAL TRUE)
