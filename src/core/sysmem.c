/* crossdyn: the memory a run may plan to use (sysmem_impl.h). */
#include <unistd.h>

#include "core/sysmem_impl.h"

double xd_memory_budget(void) {
  long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? 0.75 * (double)pages * (double)page
                               : 0.75 * 8.0 * 1024 * 1024 * 1024;
}
