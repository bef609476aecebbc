/* A program that has only dlopen and dlsym: no header-linked symbol, no
 * struct of the C API (the parser takes NULL options, every call handles,
 * numbers and strings). It reads a capture, forms the sets with the
 * library's grouping, calibrates and prints, and must give the bytes the
 * native CLI gives for the same file: `magcal calibrate FILE --json` and the
 * text report, by azimuth and by turns.
 *   test_capi_dlopen LIBMAGCAL CAPTURE_CSV TURNS_LOG CLI
 * The header is included for its enums and typedefs only: MAGCAL_API
 * functions are never called by name. */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "magcal.h"

#define CHECK(cond)                                                     \
  do {                                                                  \
    if (!(cond)) {                                                      \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
      exit(1);                                                          \
    }                                                                   \
  } while (0)

/* The library's functions, looked up by name. */
static struct {
  const char* (*last_error)(void);
  const char* (*status_string)(int);
  int (*parser_create)(const void*, magcal_parser**);
  int (*parser_feed)(magcal_parser*, const char*, size_t);
  int (*parser_finish)(magcal_parser*);
  void (*parser_free)(magcal_parser*);
  int (*sets_create)(int, magcal_sets**);
  int (*sets_add_parser)(magcal_sets*, magcal_parser*);
  int (*sets_finish)(magcal_sets*);
  size_t (*sets_count)(const magcal_sets*);
  int (*sets_info)(const magcal_sets*, size_t, const char**, uint64_t*, uint64_t*);
  void (*sets_free)(magcal_sets*);
  int (*calibrate_sets)(const magcal_sets*, const magcal_parser*, const magcal_options*, magcal_report**);
  int (*report_json)(const magcal_report*, char*, size_t, size_t*);
  int (*report_text)(const magcal_report*, const char*, char*, size_t, size_t*);
  int (*report_field)(const magcal_report*, const char*, size_t, double*, size_t, size_t*);
  void (*report_free)(magcal_report*);
} L;

static void* must(void* lib, const char* name) {
  void* f = dlsym(lib, name);
  if (f == NULL) {
    fprintf(stderr, "dlsym %s: %s\n", name, dlerror());
    exit(1);
  }
  return f;
}
#define BIND(field, name) memcpy(&L.field, &(void*){must(lib, name)}, sizeof(void*))

static void ok(int status, const char* what) {
  if (status != 0) {
    fprintf(stderr, "%s: %s: %s\n", what, L.status_string(status), L.last_error());
    exit(1);
  }
}

static char* slurp(FILE* f, size_t* n) {
  size_t cap = 1 << 16, len = 0;
  char* b = malloc(cap);
  CHECK(b != NULL);
  for (size_t got; (got = fread(b + len, 1, cap - len, f)) > 0;) {
    len += got;
    if (len == cap) {
      cap *= 2;
      b = realloc(b, cap);
      CHECK(b != NULL);
    }
  }
  b[len < cap ? len : cap - 1] = '\0';
  *n = len;
  return b;
}

static char* run(const char* cmd) {
  FILE* p = popen(cmd, "r");
  CHECK(p != NULL);
  size_t n = 0;
  char* out = slurp(p, &n);
  CHECK(pclose(p) == 0);
  return out;
}

static char* report_string(const magcal_report* r, const char* input, int json) {
  size_t need = 0;
  ok(json ? L.report_json(r, NULL, 0, &need) : L.report_text(r, input, NULL, 0, &need), "size query");
  char* buf = malloc(need);
  CHECK(buf != NULL);
  ok(json ? L.report_json(r, buf, need, &need) : L.report_text(r, input, buf, need, &need), "report");
  return buf;
}

/* Parses `path` through the library's parser, groups it `by`, calibrates. */
static magcal_report* calibrate_file(const char* path, int by, size_t* n_sets, char* first_label, size_t label_cap) {
  FILE* f = fopen(path, "rb");
  CHECK(f != NULL);
  size_t n = 0;
  char* text = slurp(f, &n);
  fclose(f);
  magcal_parser* p = NULL;
  ok(L.parser_create(NULL, &p), "parser_create");
  /* Fed in pieces that split lines, as a stream arrives. */
  for (size_t at = 0; at < n; at += 777) ok(L.parser_feed(p, text + at, n - at < 777 ? n - at : 777), "feed");
  ok(L.parser_finish(p), "finish");
  magcal_sets* s = NULL;
  ok(L.sets_create(by, &s), "sets_create");
  ok(L.sets_add_parser(s, p), "sets_add_parser");
  ok(L.sets_finish(s), "sets_finish");
  *n_sets = L.sets_count(s);
  const char* label = NULL;
  uint64_t first = 0, last = 0;
  ok(L.sets_info(s, 0, &label, &first, &last), "sets_info");
  CHECK(first >= 1 && last >= first);
  snprintf(first_label, label_cap, "%s", label);
  magcal_report* r = NULL;
  ok(L.calibrate_sets(s, p, NULL, &r), "calibrate_sets");
  L.sets_free(s);
  L.parser_free(p);
  free(text);
  return r;
}

static void same(const char* what, const char* ours, const char* cli) {
  if (strcmp(ours, cli) != 0) {
    size_t i = 0;
    while (ours[i] && ours[i] == cli[i]) ++i;
    fprintf(stderr, "%s differs from the CLI's at byte %zu:\n--- library\n%.200s\n--- CLI\n%.200s\n", what, i,
            ours + (i > 40 ? i - 40 : 0), cli + (i > 40 ? i - 40 : 0));
    exit(1);
  }
}

int main(int argc, char** argv) {
  if (argc != 5) {
    fprintf(stderr, "usage: %s LIBMAGCAL CAPTURE_CSV TURNS_LOG CLI\n", argv[0]);
    return 2;
  }
  void* lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
  if (lib == NULL) {
    fprintf(stderr, "dlopen %s: %s\n", argv[1], dlerror());
    return 1;
  }
  BIND(last_error, "magcal_last_error");
  BIND(status_string, "magcal_status_string");
  BIND(parser_create, "magcal_parser_create");
  BIND(parser_feed, "magcal_parser_feed");
  BIND(parser_finish, "magcal_parser_finish");
  BIND(parser_free, "magcal_parser_free");
  BIND(sets_create, "magcal_sets_create");
  BIND(sets_add_parser, "magcal_sets_add_parser");
  BIND(sets_finish, "magcal_sets_finish");
  BIND(sets_count, "magcal_sets_count");
  BIND(sets_info, "magcal_sets_info");
  BIND(sets_free, "magcal_sets_free");
  BIND(calibrate_sets, "magcal_calibrate_sets");
  BIND(report_json, "magcal_report_json");
  BIND(report_text, "magcal_report_text");
  BIND(report_field, "magcal_report_field");
  BIND(report_free, "magcal_report_free");

  /* By azimuth: the bundled capture, 8 headings. */
  size_t n_sets = 0;
  char label[64];
  magcal_report* r = calibrate_file(argv[2], MAGCAL_SETS_BY_AZIMUTH, &n_sets, label, sizeof label);
  CHECK(n_sets == 8);
  CHECK(label[0] == '\0'); /* numeric azimuths have no label */
  char cmd[4096];
  snprintf(cmd, sizeof cmd, "'%s' calibrate '%s' --json", argv[4], argv[2]);
  char* cli_json = run(cmd);
  char* json = report_string(r, argv[2], 1);
  same("JSON (by azimuth)", json, cli_json);
  snprintf(cmd, sizeof cmd, "'%s' calibrate '%s'", argv[4], argv[2]);
  char* cli_text = run(cmd);
  char* text = report_string(r, argv[2], 0);
  same("text (by azimuth)", text, cli_text);
  /* The numbers that matter, by name: the calibration's b, not set 0's. */
  double v[4];
  size_t n = 0;
  ok(L.report_field(r, "b", MAGCAL_WHOLE, v, 4, &n), "field b");
  CHECK(n == 2 && fabs(v[0] - 1499.56) < 0.01 && fabs(v[1] - -899.38) < 0.01);
  const double b[2] = {v[0], v[1]};
  ok(L.report_field(r, "azimuths.b", 0, v, 4, &n), "field azimuths.b");
  CHECK(n == 2 && fabs(v[0] - 1608.5) < 0.1 && fabs(v[1] - -949.3) < 0.1);
  const double b0[2] = {v[0], v[1]};
  CHECK(L.report_field(r, "b", 0, v, 4, &n) == MAGCAL_INVALID_ARGUMENT);
  ok(L.report_field(r, "input.samples", MAGCAL_WHOLE, v, 4, &n), "field input.samples");
  CHECK(n == 1 && v[0] == 2880);
  printf("by azimuth: %zu sets, b = %.2f %.2f (set 0's %.1f %.1f); JSON %zu bytes and text %zu bytes equal to the CLI's\n",
         n_sets, b[0], b[1], b0[0], b0[1], strlen(json), strlen(text));
  free(cli_json), free(json), free(cli_text), free(text);
  L.report_free(r);

  /* By turns: an unlabelled MotionCal log, split into complete turns. */
  r = calibrate_file(argv[3], MAGCAL_SETS_BY_TURNS, &n_sets, label, sizeof label);
  CHECK(n_sets >= 2);
  CHECK(strcmp(label, "turn 1") == 0);
  snprintf(cmd, sizeof cmd, "'%s' calibrate '%s' --sets turns --json", argv[4], argv[3]);
  cli_json = run(cmd);
  json = report_string(r, argv[3], 1);
  same("JSON (by turns)", json, cli_json);
  snprintf(cmd, sizeof cmd, "'%s' calibrate '%s' --sets turns", argv[4], argv[3]);
  cli_text = run(cmd);
  text = report_string(r, argv[3], 0);
  same("text (by turns)", text, cli_text);
  printf("by turns: %zu sets equal to the CLI's\n", n_sets);
  free(cli_json), free(json), free(cli_text), free(text);
  L.report_free(r);
  dlclose(lib);
  return 0;
}
