/* crossdyn (private): the /longterm layout shared by its writer and reader
 * (longterm_io.c) and its check (longterm_check.c). */
#ifndef CROSSDYN_IO_LONGTERM_IMPL_H
#define CROSSDYN_IO_LONGTERM_IMPL_H

#include <stddef.h>

/* The dataset names of the layout into names[0..max-1]: kind 0 the fields
 * (cycle x node), 1 the scalars (cycle; "cycle" last: the row count), 2
 * the jump log (/longterm/jumps). Returns their count. */
size_t xd_lt_names(int kind, const char **names, size_t max);

#endif
