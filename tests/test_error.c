/* The error context: the first failure's message, and the context that the
 * callers add in front of it on the way out (outermost first). */
#include <string.h>

#include "xd_test_util.h"

static void test_context_chain(void **state) {
  (void)state;
  xd_error err;
  xd_error_clear(&err);
  /* no failure: the context is not recorded */
  assert_int_equal(xd_error_context(&err, "outer"), XD_OK);
  assert_string_equal(err.msg, "");
  assert_int_equal(xd_error_set(&err, XD_ERR_INPUT, "the cause %d", 7),
                   XD_ERR_INPUT);
  /* a second failure does not replace the first */
  xd_error_set(&err, XD_ERR_IO, "a later symptom");
  assert_int_equal(xd_error_context(&err, "middle %s", "m"), XD_ERR_INPUT);
  xd_error_context(&err, "outer\nline");
  assert_string_equal(err.msg, "outer line: middle m: the cause 7");
  assert_int_equal(err.code, XD_ERR_INPUT);
  assert_int_equal(xd_error_context(NULL, "x"), XD_OK);
}

/* A chain longer than the buffer keeps the outermost start and the cause's
 * end, joined by "...". */
static void test_context_truncation(void **state) {
  (void)state;
  xd_error err;
  xd_error_clear(&err);
  char cause[700], ctx[700];
  memset(cause, 'c', sizeof cause - 5);
  strcpy(cause + sizeof cause - 5, "END");
  memset(ctx, 'x', sizeof ctx - 1);
  ctx[0] = 'S', ctx[sizeof ctx - 1] = '\0';
  xd_error_set(&err, XD_ERR_SOLVER, "%s", cause);
  xd_error_context(&err, "%s", ctx);
  size_t n = strlen(err.msg);
  assert_true(n <= XD_ERROR_MSG_MAX - 1);
  assert_true(err.msg[0] == 'S');
  assert_non_null(strstr(err.msg, ": ..."));
  assert_string_equal(err.msg + n - 3, "END");
}

static int fails_inner(xd_error *err) {
  return xd_error_set(err, XD_ERR_SOLVER, "inner");
}

static int fails_outer(xd_error *err, int i) {
  XD_TRY_CTX(err, fails_inner(err), "step %d", i);
  return XD_OK;
}

static void test_try_ctx(void **state) {
  (void)state;
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(fails_outer(&err, 3), XD_ERR_SOLVER);
  assert_string_equal(err.msg, "step 3: inner");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_context_chain),
      cmocka_unit_test(test_context_truncation),
      cmocka_unit_test(test_try_ctx),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
