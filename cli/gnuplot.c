/*
 * gnuplot.c — string literals and file names for gnuplot scripts, and running gnuplot without a
 * shell (gnuplot.h).
 *
 * What gnuplot does with a script line, and why the literal is double-quoted and escaped:
 *  - before a line is parsed, text in backquotes is replaced by the output of a shell command,
 *    anywhere except inside single-quoted strings, and @name by a macro's value;
 *  - a newline ends a command wherever it is, a ';' outside a string starts another, and a line
 *    ending in a backslash continues on the next;
 *  - single-quoted strings take no escapes (a quote is doubled), but newer gnuplots read \U+XXXX
 *    in them, and octal escapes when enhanced text is on: they cannot carry a newline;
 *  - double-quoted strings read \ooo octal escapes (and \n, \t, ...), so any byte can be written.
 * So every byte that could end the literal, break its line or trigger a substitution is an octal
 * escape, and no raw backslash, backquote, @ or control byte is ever written.  tests/test_gnuplot.c
 * checks every byte 1..255 by reading the literals back through gnuplot's `print`.
 */
#include "gnuplot.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <spawn.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

static int special(unsigned char c) {
  return c < 0x20 || c == 0x7f || c == '"' || c == '\\' || c == '`' || c == '@' || c == '$';
}

void hz_gp_str(FILE* f, const char* s) {
  fputc('"', f);
  for (const unsigned char* p = (const unsigned char*)s; *p; p++) {
    if (special(*p))
      fprintf(f, "\\%03o", (unsigned)*p);
    else
      fputc(*p, f);
  }
  fputc('"', f);
}

int hz_gp_strf(FILE* f, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(NULL, 0, fmt, ap);
  va_end(ap);
  char* s = n >= 0 ? malloc((size_t)n + 1) : NULL;
  if (!s) {
    hz_gp_str(f, "");
    return -1;
  }
  va_start(ap, fmt);
  vsnprintf(s, (size_t)n + 1, fmt, ap);
  va_end(ap);
  hz_gp_str(f, s);
  free(s);
  return 0;
}

void hz_gp_path(FILE* f, const char* path) {
  if (path[0] == '/') {
    hz_gp_str(f, path);
    return;
  }
  size_t n = strlen(path);
  char* p = malloc(n + 3);
  if (!p) { /* out of memory: still no special name, only a wrong one that gnuplot reports */
    hz_gp_str(f, "./");
    return;
  }
  memcpy(p, "./", 2);
  memcpy(p + 2, path, n + 1);
  hz_gp_str(f, p);
  free(p);
}

int hz_cli_gnuplot(const char* cmd, const char* script) {
  int fd[2];
  if (pipe(fd)) {
    fprintf(stderr, "hertz %s: cannot start gnuplot: %s\n", cmd, strerror(errno));
    return -1;
  }
  /* our end of the pipe stays ours; the child's stdout and stderr are the other end */
  fcntl(fd[0], F_SETFD, FD_CLOEXEC);
  fcntl(fd[1], F_SETFD, FD_CLOEXEC);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, fd[1], 1);
  posix_spawn_file_actions_adddup2(&fa, fd[1], 2);
  /* the script is a path we made (absolute, under the temporary folder); "./" keeps any other
   * from being read as an option */
  char* path = NULL;
  if (script[0] != '/' && !(path = malloc(strlen(script) + 3))) {
    posix_spawn_file_actions_destroy(&fa);
    close(fd[0]), close(fd[1]);
    fprintf(stderr, "hertz %s: out of memory\n", cmd);
    return -1;
  }
  if (path) strcat(strcpy(path, "./"), script);
  char* argv[] = {"gnuplot", "-d", path ? path : (char*)script, NULL};
  pid_t pid;
  int rc = posix_spawnp(&pid, "gnuplot", &fa, NULL, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  free(path);
  close(fd[1]);
  if (rc) {
    close(fd[0]);
    fprintf(stderr, "hertz %s: cannot run gnuplot: %s (scripts/setup.sh installs gnuplot-nox)\n",
            cmd, strerror(rc));
    return -1;
  }
  FILE* p = fdopen(fd[0], "r");
  int noisy = 0;
  if (p) {
    char line[1024];
    while (fgets(line, sizeof line, p)) {
      if (!noisy++) fprintf(stderr, "hertz %s: gnuplot says:\n", cmd);
      fputs(line, stderr);
    }
    fclose(p);
  } else {
    close(fd[0]);
  }
  int st = 0;
  while (waitpid(pid, &st, 0) < 0)
    if (errno != EINTR) return -1;
  if (WIFEXITED(st) && WEXITSTATUS(st) == 0) return 0;
  if (WIFEXITED(st) && WEXITSTATUS(st) == 127)
    fprintf(stderr, "hertz %s: cannot run gnuplot (scripts/setup.sh installs gnuplot-nox)\n", cmd);
  else if (WIFSIGNALED(st))
    fprintf(stderr, "hertz %s: gnuplot was stopped by signal %d\n", cmd, WTERMSIG(st));
  return -1;
}

int hz_gp_tmpdir(char* dir, size_t n, const char* cmd) {
  snprintf(dir, n, "/tmp/hertz-%.16s-XXXXXX", cmd);
  if (mkdtemp(dir)) return 0;
  fprintf(stderr, "hertz %s: cannot make a temporary folder: %s\n", cmd, strerror(errno));
  return -1;
}

void hz_gp_rmdir(const char* dir) {
  DIR* d = opendir(dir);
  if (d) {
    struct dirent* e;
    while ((e = readdir(d))) {
      if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
      char* p = malloc(strlen(dir) + strlen(e->d_name) + 2);
      if (!p) continue;
      sprintf(p, "%s/%s", dir, e->d_name);
      unlink(p);
      free(p);
    }
    closedir(d);
  }
  rmdir(dir);
}
