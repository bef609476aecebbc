/* The bad-input table of docs/bad-inputs.md, C API layer (plain C99), the
 * rows about text input: over-long lines, binary garbage, invalid UTF-8,
 * calibration JSON from a future schema or with missing fields, the parser's
 * sample cap. As in test_capi_bad_inputs.c: the specific status, the gist of
 * magcal_last_error(), NULL out-handles after a failure, and a parser that
 * still works afterwards. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bad_inputs_helpers.h"

static void test_10mb_line_without_newline(void) {
  const size_t big = 10u << 20, chunk = 65536;
  char* buf = (char*)malloc(chunk);
  magcal_parser* p = new_parser(NULL);
  uint64_t line = 0;
  magcal_status why = MAGCAL_OK;
  const char* msg = NULL;
  size_t off;
  char* doc;
  memset(buf, '7', chunk);
  for (off = 0; off < big; off += chunk) CHECK_STATUS(magcal_parser_feed(p, buf, chunk), MAGCAL_OK);
  CHECK_STATUS(magcal_parser_finish(p), MAGCAL_OK);
  CHECK(magcal_parser_pending(p) == 0);
  CHECK(magcal_parser_rejected_count(p) == 1);
  CHECK_STATUS(magcal_parser_rejected(p, 0, &line, &why, &msg), MAGCAL_OK);
  CHECK(line == 1 && why == MAGCAL_LINE_TOO_LONG && msg != NULL && strlen(msg) < 200);
  parser_still_works(p);
  magcal_parser_free(p);
  /* The same 10 MB as a JSON document: under the 16 MiB cap, so read and rejected as malformed. */
  doc = (char*)malloc(big);
  memset(doc, ' ', big);
  doc[0] = '{';
  CHECK_STATUS(json_status(doc, big), MAGCAL_PARSE_ERROR);
  CHECK_ERROR_MENTIONS("byte");
  free(doc);
  free(buf);
}

static void test_binary_garbage(void) {
  char junk[65536];
  size_t i, off, n;
  uint32_t k = 12345;
  const char* msg;
  magcal_status why;
  magcal_parser_options po = magcal_parser_default_options();
  magcal_parser* p;
  magcal_sample s[64];
  po.max_rejects_kept = 50;
  p = new_parser(&po);
  for (i = 0; i < sizeof junk; ++i) {
    k = k * 1103515245u + 12345u;
    junk[i] = (char)(k >> 24);
  }
  for (off = 0; off < sizeof junk; off += 777) {
    n = sizeof junk - off < 777 ? sizeof junk - off : 777;
    CHECK_STATUS(magcal_parser_feed(p, junk + off, n), MAGCAL_OK);
  }
  CHECK_STATUS(magcal_parser_finish(p), MAGCAL_OK);
  CHECK(magcal_parser_rejected_count(p) > 0);
  CHECK(magcal_parser_rejected_kept(p) <= 50);
  for (i = 0; i < magcal_parser_rejected_kept(p); ++i) {
    CHECK_STATUS(magcal_parser_rejected(p, i, NULL, &why, &msg), MAGCAL_OK);
    CHECK(why == MAGCAL_PARSE_ERROR || why == MAGCAL_LINE_TOO_LONG);
    for (; *msg; ++msg) CHECK(*msg >= 0x20 && *msg < 0x7f);
  }
  do CHECK_STATUS(magcal_parser_take_samples(p, s, 64, &n), MAGCAL_OK);
  while (n == 64);
  CHECK_STATUS(magcal_parser_reset(p), MAGCAL_OK);
  parser_still_works(p);
  magcal_parser_free(p);
  CHECK_STATUS(json_status(junk, sizeof junk), MAGCAL_PARSE_ERROR);
  for (msg = magcal_last_error(); *msg; ++msg) CHECK(*msg >= 0x20 && *msg < 0x7f);
  CHECK_STATUS(json_status("\0\0\0\0", 4), MAGCAL_PARSE_ERROR);
}

static void test_invalid_utf8(void) {
  const char text[] = "x,y\n\xC0\xAF,1\n1,\x80\n\xE2\x82,3\n\xFF\xFE" "1,2\n5,6\n";
  const char doc[] =
      "{\"schema\":\"magcal.calibration\",\"version\":1,\"K\":[[1,0],[0,1]],\"b\":[0,0],\"note\":\"\xC0\xAF\"}";
  magcal_parser* p = new_parser(NULL);
  magcal_sample s[4];
  size_t n = 0, i;
  magcal_status why;
  const char* msg;
  CHECK_STATUS(magcal_parser_feed(p, text, sizeof text - 1), MAGCAL_OK);
  CHECK_STATUS(magcal_parser_take_samples(p, s, 4, &n), MAGCAL_OK);
  CHECK(n == 1 && s[0].x == 5 && s[0].line == 6);
  CHECK(magcal_parser_rejected_count(p) == 4);
  for (i = 0; i < 4; ++i) {
    CHECK_STATUS(magcal_parser_rejected(p, i, NULL, &why, &msg), MAGCAL_OK);
    CHECK(why == MAGCAL_PARSE_ERROR && strstr(msg, "\\x") != NULL);
  }
  parser_still_works(p);
  magcal_parser_free(p);
  /* In a JSON string, even one the reader would ignore: malformed. */
  CHECK_STATUS(json_status(doc, sizeof doc - 1), MAGCAL_PARSE_ERROR);
  CHECK_ERROR_MENTIONS("UTF-8");
}

/* Documents the reader refuses by their schema: from a newer library, or a
 * field missing or of the wrong type; each message names what is wrong
 * (NULL: not checked). */
static void test_future_schema_or_missing_fields(void) {
  static const struct {
    const char* json;
    const char* mentions;
  } bad[] = {
      {"{\"schema\":\"magcal.calibration\",\"version\":3,\"K\":[[1,0],[0,1]],\"b\":[0,0]}",
       "version 3 is newer than this library (2)"},
      {"{\"schema\":\"magcal.calibration\",\"version\":1,\"K\":[[1,0],[0,1]],\"b\":[0,0],"
       "\"correction\":{\"order\":1,\"constant_deg\":0,\"sin_deg\":[0],\"cos_deg\":[0]}}",
       "\"correction\" needs schema version 2"},
      {"{\"schema\":\"magcal.calibration\",\"version\":2,\"K\":[[1,0],[0,1]],\"b\":[0,0],"
       "\"correction\":{\"order\":9,\"constant_deg\":0,\"sin_deg\":[0],\"cos_deg\":[0]}}",
       "\"correction.order\" must be an integer in [1, 8]"},
      {"{\"schema\":\"magcal.calibration\",\"version\":2,\"K\":[[1,0],[0,1]],\"b\":[0,0],"
       "\"correction\":{\"order\":2,\"constant_deg\":0,\"sin_deg\":[0],\"cos_deg\":[0,0]}}",
       "\"correction.sin_deg\" must be an array of 2 numbers"},
      {"{\"schema\":\"magcal.calibration\",\"version\":2,\"K\":[[1,0],[0,1]],\"b\":[0,0],"
       "\"correction\":{\"order\":1,\"sin_deg\":[0],\"cos_deg\":[0]}}",
       "missing field \"correction.constant_deg\""},

      {"{\"schema\":\"magcal.calibration\",\"version\":99,\"K\":[[1,0],[0,1]],\"b\":[0,0],\"new\":{}}", "newer"},
      {"{\"schema\":\"magcal.calibration\",\"version\":1,\"K\":[[1,0],[0,1]]}", "\"b\""},
      {"{\"schema\":\"magcal.calibration\",\"version\":1,\"b\":[0,0]}", "\"K\""},
      {"{\"version\":1,\"K\":[[1,0],[0,1]],\"b\":[0,0]}", "schema"},
      {"{\"schema\":\"magcal.calibration\",\"version\":\"1\",\"K\":[[1,0],[0,1]],\"b\":[0,0]}", "version"},
      {"{\"schema\":\"magcal.calibration\",\"version\":0,\"K\":[[1,0],[0,1]],\"b\":[0,0]}", NULL},
      {"{\"schema\":\"magcal.calibration\",\"version\":1,\"K\":[[1,0],[0,1]],\"b\":[0,null]}", "b[1]"},
  };
  size_t i;
  for (i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
    CHECK_STATUS(JSON_STATUS(bad[i].json), MAGCAL_SCHEMA_ERROR);
    if (bad[i].mentions) CHECK_ERROR_MENTIONS(bad[i].mentions);
  }
  CHECK_STATUS(JSON_STATUS("{\"schema\":\"magcal.calibration\",\"version\":1,\"K\":[[1,0],[0,1]],\"b\":[0,0]}"), MAGCAL_OK);
}

static void test_parser_sample_cap(void) {
  magcal_parser_options po = magcal_parser_default_options();
  magcal_parser* p;
  magcal_sample s[8];
  size_t n = 0;
  const char text[] = "1,2\n3,4\n5,6\n7,8\n";
  po.max_samples = 3;
  p = new_parser(&po);
  CHECK_STATUS(magcal_parser_feed(p, text, sizeof text - 1), MAGCAL_LIMIT_EXCEEDED);
  CHECK_ERROR_MENTIONS("max_samples");
  CHECK_STATUS(magcal_parser_take_samples(p, s, 8, &n), MAGCAL_OK);
  CHECK(n == 3 && s[2].x == 5);
  CHECK_STATUS(magcal_parser_reset(p), MAGCAL_OK);
  parser_still_works(p);
  magcal_parser_free(p);
}

int main(void) {
  test_10mb_line_without_newline();
  test_binary_garbage();
  test_invalid_utf8();
  test_future_schema_or_missing_fields();
  test_parser_sample_cap();
  return TEST_SUMMARY("test_capi_bad_text");
}
