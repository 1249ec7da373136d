/* crossdyn (private): the memory a run may plan to use. */
#ifndef CROSSDYN_SYSMEM_IMPL_H
#define CROSSDYN_SYSMEM_IMPL_H

/* 3/4 of the machine's physical memory in bytes (8 GiB when unknown): an
 * estimate above it is bad input, refused before anything is allocated. */
double xd_memory_budget(void);

#endif
