# libFuzzer targets (docs/fuzzing.md), one per reader of outside input.
# Configure with clang and -DCROSSDYN_FUZZ=ON (scripts/fuzz.sh does it);
# build them with `cmake --build B --target fuzzers`.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CROSSDYN_FUZZ needs clang (libFuzzer); configure with "
                      "-DCMAKE_C_COMPILER=clang")
endif()

set(XD_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                  -fno-omit-frame-pointer)

# the library's objects (both libraries): coverage instrumentation and the
# sanitizers, no libFuzzer main; the targets link crossdyn_static (the
# private readers they drive are not exported from libcrossdyn.so)
target_compile_options(crossdyn_objects PRIVATE -fsanitize=fuzzer-no-link ${XD_FUZZ_FLAGS})
target_link_options(crossdyn PRIVATE -fsanitize=address,undefined)
target_link_options(crossdyn_static INTERFACE -fsanitize=address,undefined)

set(XD_FUZZ_TARGETS fuzz_case fuzz_table fuzz_restart fuzz_record fuzz_trajectory)
foreach(t IN LISTS XD_FUZZ_TARGETS)
  add_executable(${t} ${t}.c)
  target_include_directories(${t} PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer ${XD_FUZZ_FLAGS}
                         ${XD_WARNINGS})
  target_compile_definitions(${t} PRIVATE _POSIX_C_SOURCE=200809L _GNU_SOURCE)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${t} PRIVATE crossdyn_static ${CMAKE_DL_LIBS} ${MATH_LIB})
endforeach()
# shared parts: one udunits2 system per process (xd_fuzz_units.c), HDF5
# files from fuzz bytes and checked HDF5 calls (xd_fuzz_h5.c); the functions
# they interpose are exported so that the libraries' own calls reach them
foreach(t fuzz_case fuzz_record)
  target_sources(${t} PRIVATE xd_fuzz_units.c)
  target_link_libraries(${t} PRIVATE PkgConfig::UDUNITS)
  target_link_options(${t} PRIVATE -Wl,--export-dynamic-symbol=ut_read_xml
                      -Wl,--export-dynamic-symbol=ut_free_system)
endforeach()
foreach(t fuzz_restart fuzz_record fuzz_trajectory)
  target_sources(${t} PRIVATE xd_fuzz_h5.c)
  target_link_libraries(${t} PRIVATE PkgConfig::HDF5)
  target_link_options(${t} PRIVATE
                      -Wl,--export-dynamic-symbol=H5Sget_simple_extent_dims
                      -Wl,--export-dynamic-symbol=H5Dread
                      -Wl,--export-dynamic-symbol=H5Aread)
endforeach()

add_custom_target(fuzzers DEPENDS ${XD_FUZZ_TARGETS})
