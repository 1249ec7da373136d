/** @file
 * @brief The export macro of the public API.
 *
 * libcrossdyn is built with `-fvisibility=hidden`: only the declarations
 * marked XD_API in include/crossdyn/ are exported from the shared library
 * (`nm -D --defined-only libcrossdyn.so` lists them and nothing else; the
 * CTest test `exports` checks it). The private functions of src/ reach the
 * tests, benchmarks and fuzz targets through the static library of the same
 * sources (crossdyn_static). */
#ifndef CROSSDYN_EXPORT_H
#define CROSSDYN_EXPORT_H

#if defined(__GNUC__) || defined(__clang__)
/** Marks a public function or object of libcrossdyn (default visibility). */
#define XD_API __attribute__((visibility("default")))
#else
#define XD_API
#endif

#endif
