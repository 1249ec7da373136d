/* crossdyn: SHA-256 of a byte string as hex (libmd, BSD licence). */
#include <sha2.h>
#include <stdint.h>
#include <string.h>

#include "core/hash_impl.h"

void xd_sha256_hex(const void *data, size_t len, char out[XD_SHA256_HEX]) {
  char buf[SHA256_DIGEST_STRING_LENGTH];
  if (!SHA256Data((const uint8_t *)data, len, buf)) buf[0] = '\0';
  memcpy(out, buf, XD_SHA256_HEX);
  out[XD_SHA256_HEX - 1] = '\0';
}
