cmake_minimum_required(VERSION 3.25)
project(crossdyn VERSION 0.1.0 LANGUAGES C)

option(CROSSDYN_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(CROSSDYN_BUILD_TESTS "Build the cmocka tests" ON)
option(CROSSDYN_FUZZ "Build the libFuzzer targets (clang)" OFF)
option(CROSSDYN_MPI "Sweeps over MPI ranks when CMake finds MPI" ON)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O2 -g")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
# installed programs find libcrossdyn relative to themselves (any --prefix)
file(RELATIVE_PATH XD_BIN_TO_LIB ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBDIR})
set(XD_INSTALL_RPATH "$ORIGIN/${XD_BIN_TO_LIB}")
file(RELATIVE_PATH XD_BIN_TO_DATA ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/crossdyn)

# --- dependencies (all Debian 12 packages; scripts/install-deps.sh) ----------
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS ida cvode arkode sunlinsolklu sunmatrixsparse nvecserial)
find_package(LAPACK REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(UDUNITS REQUIRED IMPORTED_TARGET udunits)
pkg_check_modules(LIBMD REQUIRED IMPORTED_TARGET libmd)
set(HDF5_PREFER_PARALLEL FALSE)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-serial)
find_library(HDF5_HL_LIB NAMES hdf5_serial_hl hdf5_hl
             HINTS ${HDF5_LIBRARY_DIRS} REQUIRED)
find_library(MATH_LIB m REQUIRED)
# liquid-dsp (MIT): Butterworth design and resampling for the measurements
find_path(LIQUID_INCLUDE_DIR liquid/liquid.h REQUIRED)
find_library(LIQUID_LIB liquid REQUIRED)
# cminpack (BSD-style Minpack licence): Levenberg-Marquardt of calibrate
pkg_check_modules(CMINPACK REQUIRED IMPORTED_TARGET cminpack)

set(XD_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
set(XD_SANITIZE_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)

# --- generated sources: version, git commit, embedded default case ------------
# the commit is read at every build (cmake/gitversion.cmake), not only at
# configure time, and marked -dirty for a modified work tree
add_custom_target(xd_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR}
          -DIN=${CMAKE_SOURCE_DIR}/cmake/version.c.in
          -DOUT=${CMAKE_BINARY_DIR}/generated/version.c
          -DPROJECT_VERSION=${PROJECT_VERSION}
          -P ${CMAKE_SOURCE_DIR}/cmake/gitversion.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/version.c
  COMMENT "Reading the git commit")

set(XD_DEFAULT_CASE ${CMAKE_SOURCE_DIR}/cases/reference.ini)
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/generated/default_case.c
  COMMAND ${CMAKE_COMMAND} -DIN=${XD_DEFAULT_CASE}
          -DOUT=${CMAKE_BINARY_DIR}/generated/default_case.c
          -DSYMBOL=xd_default_case_text
          -P ${CMAKE_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${XD_DEFAULT_CASE} ${CMAKE_SOURCE_DIR}/cmake/embed.cmake
  COMMENT "Embedding the default case")

# --- the library -------------------------------------------------------------
file(GLOB XD_LIB_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/src/*/*.c ${CMAKE_SOURCE_DIR}/src/*/*/*.c)
list(FILTER XD_LIB_SOURCES EXCLUDE REGEX ".*/src/cli/.*")
list(FILTER XD_LIB_SOURCES EXCLUDE REGEX ".*/src/sweep/mpi/.*")

# The sources compile once (position-independent, -fvisibility=hidden) into
# two libraries: libcrossdyn.so exports only the XD_API declarations of
# include/crossdyn/ (include/crossdyn/export.h; test `exports`), and
# crossdyn_static, not installed, gives the tests, benchmarks, validation
# studies and fuzz targets the private functions of src/ too.
set(XD_LIB_DEPS SUNDIALS::ida SUNDIALS::cvode SUNDIALS::arkode
    SUNDIALS::sunlinsolklu SUNDIALS::sunmatrixsparse SUNDIALS::nvecserial
    PkgConfig::INIH PkgConfig::UDUNITS PkgConfig::LIBMD
    PkgConfig::HDF5 ${HDF5_HL_LIB}
    LAPACK::LAPACK ${LIQUID_LIB} PkgConfig::CMINPACK ${MATH_LIB})
add_library(crossdyn_objects OBJECT ${XD_LIB_SOURCES}
            ${CMAKE_BINARY_DIR}/generated/version.c
            ${CMAKE_BINARY_DIR}/generated/default_case.c)
add_dependencies(crossdyn_objects xd_version)
set_target_properties(crossdyn_objects PROPERTIES
  POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden)
target_include_directories(crossdyn_objects
  PUBLIC ${CMAKE_SOURCE_DIR}/include PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_compile_options(crossdyn_objects PRIVATE ${XD_WARNINGS})
target_compile_definitions(crossdyn_objects PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(crossdyn_objects PRIVATE ${XD_LIB_DEPS})

add_library(crossdyn SHARED $<TARGET_OBJECTS:crossdyn_objects>)
add_library(crossdyn::crossdyn ALIAS crossdyn)
target_include_directories(crossdyn
  PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(crossdyn PRIVATE ${XD_LIB_DEPS})
set_target_properties(crossdyn PROPERTIES VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR})

add_library(crossdyn_static STATIC $<TARGET_OBJECTS:crossdyn_objects>)
target_include_directories(crossdyn_static
  PUBLIC ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(crossdyn_static PUBLIC ${XD_LIB_DEPS})
if(CROSSDYN_SANITIZE)
  target_compile_options(crossdyn_objects PUBLIC ${XD_SANITIZE_FLAGS})
  foreach(t crossdyn crossdyn_static)
    target_compile_options(${t} INTERFACE ${XD_SANITIZE_FLAGS})
    target_link_options(${t} PUBLIC -fsanitize=address,undefined)
  endforeach()
endif()

# --- the executable ----------------------------------------------------------
file(GLOB XD_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.c)
add_executable(crossdyn_cli ${XD_CLI_SOURCES})
set_target_properties(crossdyn_cli PROPERTIES OUTPUT_NAME crossdyn)
target_include_directories(crossdyn_cli PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_compile_options(crossdyn_cli PRIVATE ${XD_WARNINGS})
target_compile_definitions(crossdyn_cli PRIVATE _POSIX_C_SOURCE=200809L)
# the program uses private functions of src/ (units, clock, the sweep's
# queue), so it links the static library and needs no libcrossdyn.so; the
# relative RUNPATH keeps any installed program that links it working
target_link_libraries(crossdyn_cli PRIVATE crossdyn_static ${MATH_LIB})
set_target_properties(crossdyn_cli PROPERTIES INSTALL_RPATH "${XD_INSTALL_RPATH}")
target_compile_definitions(crossdyn_cli PRIVATE
  XD_BUILD_BIN_DIR="${CMAKE_BINARY_DIR}"
  XD_BUILD_POSTPROCESS_DIR="${CMAKE_SOURCE_DIR}/postprocess"
  XD_INSTALL_BIN_TO_DATA="${XD_BIN_TO_DATA}")

# --- the sweep's MPI work queue (optional): a small static library, so that
# libcrossdyn itself does not link MPI (docs/sweeps.md) ------------------------
if(CROSSDYN_MPI)
  find_package(MPI COMPONENTS C)
  find_package(Threads)
endif()
if(CROSSDYN_MPI AND MPI_C_FOUND AND Threads_FOUND)
  add_library(crossdyn_mpi STATIC ${CMAKE_SOURCE_DIR}/src/sweep/mpi/sweep_mpi.c)
  add_library(crossdyn::crossdyn_mpi ALIAS crossdyn_mpi)
  target_include_directories(crossdyn_mpi PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_compile_options(crossdyn_mpi PRIVATE ${XD_WARNINGS})
  target_compile_definitions(crossdyn_mpi PRIVATE _POSIX_C_SOURCE=200809L)
  target_link_libraries(crossdyn_mpi PUBLIC crossdyn_static MPI::MPI_C Threads::Threads)
  target_link_libraries(crossdyn_cli PRIVATE crossdyn_mpi)
  target_compile_definitions(crossdyn_cli PRIVATE XD_HAVE_MPI=1)
  set(XD_MPIEXEC ${MPIEXEC_EXECUTABLE})
  message(STATUS "crossdyn sweep: MPI work queue (${MPIEXEC_EXECUTABLE})")
else()
  set(XD_MPIEXEC "")
  message(STATUS "crossdyn sweep: serial only (no MPI)")
endif()

# --- install and package config ----------------------------------------------
install(TARGETS crossdyn EXPORT crossdynTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS crossdyn_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/crossdyn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT crossdynTargets NAMESPACE crossdyn::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/crossdyn)
configure_package_config_file(cmake/crossdynConfig.cmake.in
  ${CMAKE_BINARY_DIR}/crossdynConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/crossdyn)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/crossdynConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/crossdynConfig.cmake
              ${CMAKE_BINARY_DIR}/crossdynConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/crossdyn)

# pkg-config beside the CMake package (relocatable through ${pcfiledir})
file(RELATIVE_PATH XD_PC_TO_PREFIX ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig
     ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" XD_PC_TO_PREFIX "${XD_PC_TO_PREFIX}")
configure_file(cmake/crossdyn.pc.in ${CMAKE_BINARY_DIR}/crossdyn.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/crossdyn.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# the cases and the postprocess scripts (the installed program finds them
# relative to itself: DATADIR/crossdyn/postprocess), bash completion
install(DIRECTORY cases/ DESTINATION ${CMAKE_INSTALL_DATADIR}/crossdyn/cases)
install(DIRECTORY postprocess/ DESTINATION ${CMAKE_INSTALL_DATADIR}/crossdyn/postprocess
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
# the crossdyn Python package beside them (the scripts import it from
# ../python; docs/python.md)
install(DIRECTORY python/crossdyn DESTINATION ${CMAKE_INSTALL_DATADIR}/crossdyn/python
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
install(FILES scripts/bash-completion/crossdyn
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)

# the man page, from `crossdyn --help` and each command's --help (help2man)
find_program(XD_HELP2MAN help2man)
if(XD_HELP2MAN)
  add_custom_command(
    OUTPUT ${CMAKE_BINARY_DIR}/crossdyn.1
    COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:crossdyn_cli>
            -DHELP2MAN=${XD_HELP2MAN} -DOUT=${CMAKE_BINARY_DIR}/crossdyn.1
            -P ${CMAKE_SOURCE_DIR}/cmake/manpage.cmake
    DEPENDS crossdyn_cli ${CMAKE_SOURCE_DIR}/cmake/manpage.cmake
    COMMENT "Generating the man page (help2man)")
  add_custom_target(xd_man ALL DEPENDS ${CMAKE_BINARY_DIR}/crossdyn.1)
  install(FILES ${CMAKE_BINARY_DIR}/crossdyn.1
          DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "crossdyn: help2man not found, no man page")
endif()

# the API reference (Doxygen; docs/Doxyfile): cmake --build B --target docs
find_program(XD_DOXYGEN doxygen)
if(XD_DOXYGEN)
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/docs
    COMMAND ${CMAKE_COMMAND} -E env XD_SOURCE_DIR=${CMAKE_SOURCE_DIR}
            XD_DOXYGEN_OUT=${CMAKE_BINARY_DIR}/docs
            XD_VERSION=${PROJECT_VERSION}
            ${XD_DOXYGEN} ${CMAKE_SOURCE_DIR}/docs/Doxyfile
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    COMMENT "API reference: ${CMAKE_BINARY_DIR}/docs/html/index.html")
endif()

# --- tests, validation, benchmarks -------------------------------------------
if(CROSSDYN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(validation)
endif()
add_subdirectory(bench)
if(CROSSDYN_FUZZ)
  add_subdirectory(fuzz)
endif()
