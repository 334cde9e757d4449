/*
 * fuzz_common.h — what the libFuzzer harnesses share: each input goes to a file in a private
 * scratch folder (the loaders read paths, as the CLI does), and the limits are lowered so that
 * one input takes milliseconds, not the 60 s a model file may use.
 */
#ifndef HZ_FUZZ_COMMON_H
#define HZ_FUZZ_COMMON_H
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char fz_dir[256];

/* The scratch folder's parent: $TMPDIR, else /dev/shm where it is a writable folder (each input
 * is a file write; in memory they cost the harness ~25 % less time than on a disk), else /tmp. */
static const char* fz_scratch_parent(void) {
  const char* t = getenv("TMPDIR");
  if (t && *t && strlen(t) < 200) return t;
  struct stat st;
  if (stat("/dev/shm", &st) == 0 && S_ISDIR(st.st_mode) && access("/dev/shm", W_OK) == 0)
    return "/dev/shm";
  return "/tmp";
}

/* the names written, removed with the folder when the fuzzer exits */
static char fz_names[8][64];
static int fz_nnames;

static void fz_cleanup(void) {
  char path[512];
  for (int i = 0; i < fz_nnames; i++) {
    snprintf(path, sizeof path, "%s/%s", fz_dir, fz_names[i]);
    unlink(path);
  }
  rmdir(fz_dir);
}

static void fz_init(void) {
  if (fz_dir[0]) return;
  snprintf(fz_dir, sizeof fz_dir, "%s/hertz-fuzz-%ld", fz_scratch_parent(), (long)getpid());
  mkdir(fz_dir, 0700);
  atexit(fz_cleanup);
  setenv("HERTZ_LUA_INSTRUCTIONS_M", "2", 1);
  setenv("HERTZ_LUA_MEMORY_MB", "64", 1);
  setenv("HERTZ_LUA_SECONDS", "5", 1);
  setenv("HERTZ_MAX_CASES", "100000", 1);
  setenv("HERTZ_MAX_DATA_MB", "64", 1);
  setenv("HERTZ_MAX_LIST", "100000", 1);
  setenv("HERTZ_MAX_ELEMENTS", "2000", 1);
  setenv("HERTZ_MAX_MODEL_MB", "512", 1);
}

/* data -> <scratch>/name; returns the path (static storage) */
static inline const char* fz_write(const char* name, const uint8_t* data, size_t size) {
  static char path[512];
  fz_init();
  snprintf(path, sizeof path, "%s/%s", fz_dir, name);
  int known = 0;
  for (int i = 0; i < fz_nnames; i++) known |= strcmp(fz_names[i], name) == 0;
  if (!known && fz_nnames < 8 && strlen(name) < sizeof fz_names[0])
    strcpy(fz_names[fz_nnames++], name);
  FILE* f = fopen(path, "wb");
  if (!f) abort();
  if (size && fwrite(data, 1, size, f) != size) abort();
  fclose(f);
  return path;
}
#endif
