# libFuzzer targets (docs/fuzzing.md), one per reader of outside input.
# Configure with clang and -DCROSSDYN_FUZZ=ON (scripts/fuzz.sh does it);
# build them with `cmake --build B --target fuzzers`.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CROSSDYN_FUZZ needs clang (libFuzzer); configure with "
                      "-DCMAKE_C_COMPILER=clang")
endif()

set(XD_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                  -fno-omit-frame-pointer)

# the library: coverage instrumentation and the sanitizers, no libFuzzer main
target_compile_options(crossdyn PRIVATE -fsanitize=fuzzer-no-link ${XD_FUZZ_FLAGS})
target_link_options(crossdyn PRIVATE -fsanitize=address,undefined)

set(XD_FUZZ_TARGETS fuzz_case fuzz_table fuzz_restart)
foreach(t IN LISTS XD_FUZZ_TARGETS)
  add_executable(${t} ${t}.c)
  target_include_directories(${t} PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer ${XD_FUZZ_FLAGS}
                         ${XD_WARNINGS})
  target_compile_definitions(${t} PRIVATE _POSIX_C_SOURCE=200809L _GNU_SOURCE)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${t} PRIVATE crossdyn ${CMAKE_DL_LIBS} ${MATH_LIB})
endforeach()
# the harness interposes these (see the files): export them to libcrossdyn
target_link_options(fuzz_case PRIVATE -Wl,--export-dynamic-symbol=ut_read_xml
                    -Wl,--export-dynamic-symbol=ut_free_system)
target_link_libraries(fuzz_case PRIVATE PkgConfig::UDUNITS)
target_link_options(fuzz_restart PRIVATE
                    -Wl,--export-dynamic-symbol=H5Sget_simple_extent_dims)
target_link_libraries(fuzz_restart PRIVATE PkgConfig::HDF5)

add_custom_target(fuzzers DEPENDS ${XD_FUZZ_TARGETS})
