/* crossdyn fuzz targets: one udunits2 unit system per process
 * (docs/fuzzing.md).
 *
 * The case resolver and the record reader read udunits2's XML database on
 * every call (about 5 ms, 100 ms under ASan, which would hold a target near
 * 10 executions/s). This file interposes ut_read_xml/ut_free_system so that
 * the database is read once per process and kept; XD_FUZZ_FRESH_UNITS=1
 * reads it afresh each time. The kept system stays reachable, so LSan does
 * not count it. */
#include <dlfcn.h>
#include <stdlib.h>
#include <udunits2.h>

static ut_system *cached_units;

static int fresh_units(void) {
  static int fresh = -1;
  if (fresh < 0) {
    const char *e = getenv("XD_FUZZ_FRESH_UNITS");
    fresh = e && e[0] == '1';
  }
  return fresh;
}

ut_system *ut_read_xml(const char *path) {
  static ut_system *(*real)(const char *);
  if (!real) {
    *(void **)&real = dlsym(RTLD_NEXT, "ut_read_xml");
    if (!real) abort();
  }
  if (path || fresh_units()) return real(path);
  if (!cached_units) cached_units = real(NULL);
  return cached_units;
}

void ut_free_system(ut_system *sys) {
  static void (*real)(ut_system *);
  if (!real) {
    *(void **)&real = dlsym(RTLD_NEXT, "ut_free_system");
    if (!real) abort();
  }
  if (sys && sys == cached_units) return; /* kept for the next input */
  real(sys);
}
