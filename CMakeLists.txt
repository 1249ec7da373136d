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
set(CMAKE_INSTALL_RPATH "${CMAKE_INSTALL_FULL_LIBDIR}")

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

set(XD_DEFAULT_CASE ${CMAKE_SOURCE_DIR}/cases/paper-consistent.ini)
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

add_library(crossdyn SHARED ${XD_LIB_SOURCES}
            ${CMAKE_BINARY_DIR}/generated/version.c
            ${CMAKE_BINARY_DIR}/generated/default_case.c)
add_library(crossdyn::crossdyn ALIAS crossdyn)
add_dependencies(crossdyn xd_version)
target_include_directories(crossdyn
  PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_compile_options(crossdyn PRIVATE ${XD_WARNINGS})
target_link_libraries(crossdyn
  PRIVATE SUNDIALS::ida SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::sunlinsolklu
          SUNDIALS::sunmatrixsparse SUNDIALS::nvecserial
          PkgConfig::INIH PkgConfig::UDUNITS PkgConfig::LIBMD
          PkgConfig::HDF5 ${HDF5_HL_LIB}
          LAPACK::LAPACK ${LIQUID_LIB} PkgConfig::CMINPACK ${MATH_LIB})
target_compile_definitions(crossdyn PRIVATE _POSIX_C_SOURCE=200809L)
set_target_properties(crossdyn PROPERTIES VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR})
if(CROSSDYN_SANITIZE)
  target_compile_options(crossdyn PUBLIC ${XD_SANITIZE_FLAGS})
  target_link_options(crossdyn PUBLIC -fsanitize=address,undefined)
endif()

# --- the executable ----------------------------------------------------------
file(GLOB XD_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.c)
add_executable(crossdyn_cli ${XD_CLI_SOURCES})
set_target_properties(crossdyn_cli PROPERTIES OUTPUT_NAME crossdyn)
target_include_directories(crossdyn_cli PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_compile_options(crossdyn_cli PRIVATE ${XD_WARNINGS})
target_compile_definitions(crossdyn_cli PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(crossdyn_cli PRIVATE crossdyn ${MATH_LIB})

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
  target_link_libraries(crossdyn_mpi PUBLIC crossdyn MPI::MPI_C Threads::Threads)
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
