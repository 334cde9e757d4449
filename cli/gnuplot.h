/*
 * gnuplot.h — the one way hertz talks to gnuplot: text goes into a script only as a string
 * literal made by hz_gp_str (so that no byte of a name, a path or a label can end the literal,
 * start a command or reach gnuplot's shell substitutions), file names through hz_gp_path, data
 * through data files; and gnuplot runs without a shell.  docs/security.md, "The figures".
 */
#ifndef HZ_GNUPLOT_H
#define HZ_GNUPLOT_H

#include <stddef.h>
#include <stdio.h>

/* Writes s as one double-quoted gnuplot string literal, on one line, that gnuplot reads back as
 * exactly the bytes of s.  Every byte that gnuplot treats specially in a double-quoted string or
 * on a command line (the quote, the backslash, the backquote of command substitution, the @ of
 * macros, $) and every control byte (newline, carriage return, DEL, ...) is written as an octal
 * escape \ooo; the other bytes, UTF-8 or not, as they are.  The literal is text, not markup: the
 * writers put `noenhanced` on every label that carries one. */
void hz_gp_str(FILE* f, const char* s);
/* hz_gp_str of the text printf(fmt, ...) makes.  Returns 0, or -1 (and writes "") when the text
 * cannot be made (out of memory). */
int hz_gp_strf(FILE* f, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
/* A file name for `plot` or `set output`: hz_gp_str of the path, with "./" before a relative
 * one, so that none of gnuplot's special file names can be formed from it: "<cmd" (reads a
 * command's output), "|cmd" (writes to a command), "-", "+", "++", "" and "~/..." . */
void hz_gp_path(FILE* f, const char* path);

/* Runs gnuplot (from PATH, with -d: no initialisation file) on the script, without a shell: the
 * script's path is one argument.  gnuplot's standard input is /dev/null; what it prints goes to
 * stderr after "hertz CMD: gnuplot says:".  Returns 0, or -1 after printing why (not installed,
 * an error in the script). */
int hz_cli_gnuplot(const char* cmd, const char* script);

/* A private temporary folder for a figure's script and data (mode 0700): dir gets its path.
 * Returns 0, or -1 after printing why. */
int hz_gp_tmpdir(char* dir, size_t n, const char* cmd);
/* Removes the folder and the files in it (no subfolders are made there). */
void hz_gp_rmdir(const char* dir);

#endif
