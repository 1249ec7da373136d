/* crossdyn (private): content hashes (a geometry table's, in outputs). */
#ifndef CROSSDYN_HASH_IMPL_H
#define CROSSDYN_HASH_IMPL_H

#include <stddef.h>

#define XD_SHA256_HEX 65 /* 64 hex digits and the NUL */

/* SHA-256 of len bytes as 64 lowercase hex digits. */
void xd_sha256_hex(const void *data, size_t len, char out[XD_SHA256_HEX]);

#endif
