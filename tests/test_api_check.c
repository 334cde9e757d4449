/*
 * test_api_check.c — hz_api_check (engine/core/api_check.h): with HZ_DEBUG a broken invariant
 * prints "file:line: function: hz_api_check failed: what" and aborts at the call; in a build
 * without NDEBUG (Debug, the sanitizer build) the library's entry points check theirs, and a
 * release build compiles them out.  Each broken call runs in a child process.
 */
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#if defined(NDEBUG) && !defined(HZ_DEBUG)
#define LIBRARY_CHECKS 0 /* the library was compiled like this file: without its checks */
#else
#define LIBRARY_CHECKS 1
#endif
#define HZ_DEBUG 1
#include "api_check.h"
#include "test_util.h"

/* Run fn in a child; its stderr into buf; 1 if it died of SIGABRT. */
static int aborts(void (*fn)(void), char* buf, size_t n) {
  int p[2];
  if (pipe(p)) return -1;
  fflush(NULL);
  pid_t pid = fork();
  if (pid == 0) {
    close(p[0]);
    dup2(p[1], 2);
    fn();
    _exit(0);
  }
  close(p[1]);
  size_t got = 0;
  ssize_t r;
  while (got + 1 < n && (r = read(p[0], buf + got, n - 1 - got)) > 0) got += (size_t)r;
  buf[got] = '\0';
  close(p[0]);
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFSIGNALED(st) && WTERMSIG(st) == SIGABRT;
}

static int elem = 7, nelem = 3;
/* the check and the line number it reports, on one line */
/* clang-format off */
static void broken(void) { hz_api_check(elem >= 0 && elem < nelem, "an element index in range"); } enum { BROKEN_LINE = __LINE__ };
/* clang-format on */
static void kept(void) { hz_api_check(1 + 1 == 2, "arithmetic"); }

static void no_model(void) {
  hz_error err = {0};
  hz_data* d = hz_data_new(NULL, &err);
  hz_data_free(d);
}

static hz_model *ma, *mb;
static void other_model(void) {
  hz_error err = {0};
  hz_data* d = hz_data_new(ma, &err);
  hz_options o;
  hz_options_default(&o, mb);
  hz_run(mb, d, &o, NULL, NULL, &err); /* d was made for ma */
}

int main(void) {
  char buf[1024], want[256];
  CHECK(aborts(broken, buf, sizeof buf) == 1, "a broken check aborts: '%s'", buf);
  snprintf(want, sizeof want,
           "test_api_check.c:%d: broken: hz_api_check failed: an element index in range\n",
           BROKEN_LINE);
  CHECK(strstr(buf, want) != NULL, "its message: '%s' (want '%s')", buf, want);
  CHECK(aborts(kept, buf, sizeof buf) == 0 && buf[0] == '\0', "a kept check is silent: '%s'", buf);
  if (LIBRARY_CHECKS) {
    CHECK(aborts(no_model, buf, sizeof buf) == 1 &&
              strstr(buf, ": hz_data_new: hz_api_check failed: a compiled model (hz_compile)\n"),
          "hz_data_new(NULL): '%s'", buf);
    ma = hzt_model("models/examples/two_mass.lua", NULL, 0);
    mb = hzt_model("models/examples/two_mass.lua", NULL, 0);
    CHECK(aborts(other_model, buf, sizeof buf) == 1 &&
              strstr(buf, ": hz_run: hz_api_check failed: a model and a data made for it"),
          "hz_run with another model's data: '%s'", buf);
    hz_model_free(ma), hz_model_free(mb);
  } else {
    printf("  ok  the library's checks are compiled out in this build (NDEBUG)\n");
  }
  return hzt_finish();
}
