# Benchmarks: print figures, never fail on time. Not registered as tests.
file(GLOB XD_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.c)
foreach(src ${XD_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${XD_WARNINGS})
  # the benches time the paper's scheme case (cases/paper-consistent.ini)
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L
    XD_PAPER_CASE="${CMAKE_SOURCE_DIR}/cases/paper-consistent.ini")
  target_link_libraries(${name} PRIVATE crossdyn_static m)
  if(name STREQUAL "bench_solvers") # reads /pass wall_time of its runs
    target_link_libraries(${name} PRIVATE PkgConfig::HDF5)
    # and times the linear solvers on a Newton matrix of the system itself
    target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src)
    target_link_libraries(${name} PRIVATE SUNDIALS::sunlinsolklu
                          SUNDIALS::sunmatrixsparse SUNDIALS::nvecserial)
  endif()
endforeach()
# bench_sweep runs the crossdyn program (serial and under mpiexec)
if(TARGET bench_sweep)
  target_compile_definitions(bench_sweep PRIVATE
    XD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    XD_CLI_PATH="$<TARGET_FILE:crossdyn_cli>"
    XD_MPIEXEC="${XD_MPIEXEC}")
  add_dependencies(bench_sweep crossdyn_cli)
endif()
