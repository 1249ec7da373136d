/* crossdyn io/case: private parts shared by case.c, case_keys.c,
 * case_resolve.c and case_print.c.
 *
 * One static key table (case_keys.c) drives parsing, checking, conversion to
 * SI, printing, visiting and the Markdown reference (docs/cases.md). Adding a
 * section ([settlement], [longterm]) is a matter of adding rows and fields. */
#ifndef CROSSDYN_IO_CASE_IMPL_H
#define CROSSDYN_IO_CASE_IMPL_H

#include <stddef.h>

#include "crossdyn/case.h"

/* The longest line of a case file (libinih, as Debian builds it, reads at
 * most INI_MAX_LINE - 1 = 199 characters a line). */
#define XD_CASE_LINE_MAX 198

typedef enum {
  XD_KIND_QUANTITY, /* number with a unit, converted to the row's SI unit */
  XD_KIND_REAL,     /* dimensionless real number */
  XD_KIND_COUNT,    /* dimensionless count (real, may be fractional) */
  XD_KIND_INT,      /* integer (stored as long) */
  XD_KIND_ENUM,     /* one of the row's words (stored as int: word index) */
  XD_KIND_PATH,     /* file name relative to the case file's directory */
  XD_KIND_STRING    /* text stored as given (file names relative to cwd) */
} xd_key_kind;

typedef enum {
  XD_RANGE_ANY,
  XD_RANGE_POSITIVE, /* > 0 */
  XD_RANGE_NONNEG,   /* >= 0 */
  XD_RANGE_AT_LEAST, /* >= lo */
  XD_RANGE_CLOSED    /* in [lo, hi] */
} xd_key_range;

typedef struct {
  const char *section;
  const char *key;
  xd_key_kind kind;
  const char *unit;  /* SI unit string (QUANTITY), "" otherwise */
  const char *def;   /* default text; NULL = required */
  int allow_auto;    /* the word "auto" is accepted (then resolved) */
  xd_key_range range;
  double lo, hi;
  size_t offset;             /* target field in xd_params */
  size_t size;               /* target size (PATH, STRING) */
  const char *const *words;  /* ENUM: NULL-terminated, index = enum value */
  const char *meaning;       /* one line */
  const char *ref;           /* paper equation / model-notes item */
} xd_key;

extern const xd_key xd_case_keys[];
extern const size_t xd_case_num_keys;
/* Section names in table order, NULL-terminated. */
extern const char *const xd_case_sections[];

const xd_key *xd_case_find_key(const char *section, const char *key);
int xd_case_known_section(const char *section);
/* Levenshtein distance (for "did you mean"). */
size_t xd_edit_distance(const char *a, const char *b);

/* One key = value as read (file or --set). */
typedef struct {
  char *section;
  char *key;
  char *value;
  int line;   /* line in the case text; 0 for --set */
} xd_case_entry;

struct xd_case {
  char name[XD_NAME_MAX];
  char source[XD_PATH_MAX];   /* file path or "<embedded default>" */
  char base_dir[XD_PATH_MAX]; /* directory for relative file names */
  char *text;                 /* verbatim */
  char *full;                 /* text + override comments (NULL: none yet) */
  xd_case_entry *entries;
  size_t n_entries, cap_entries;
};

/* Origin of an entry for messages: "file:12" or "--set". */
void xd_case_origin(const xd_case *c, const xd_case_entry *e, char *buf,
                    size_t n);

/* A value as text for printing (numbers with %.10g). */
void xd_case_key_value_text(const xd_key *k, const xd_params *p, char *buf,
                            size_t n, double *num, int *is_number);

/* The unknown-name hint: " (did you mean 'x'?)" or the list of valid names. */
void xd_case_suggest_key(const char *section, const char *key, char *buf,
                         size_t n);
void xd_case_suggest_section(const char *section, char *buf, size_t n);

#endif
