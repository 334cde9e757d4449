/*
 * api_check.h — the invariants a caller of the public API must keep (non-NULL model, data and
 * options, data made for the model it is run with, indices in range), checked in debug builds as
 * Lua's api_check checks its C API: a broken one prints "file:line: function: hz_api_check
 * failed: what" on stderr and aborts, at the call that broke it rather than at the crash it
 * would cause later.  Active when HZ_DEBUG is defined or NDEBUG is not (CMake's Debug builds,
 * the sanitizer build); compiled out otherwise (Release, RelWithDebInfo), where it costs
 * nothing and changes nothing.
 *
 * Only for contract violations the function does not report as an error: a NULL or an index it
 * answers with a status and a message stays an error value, in every build.
 */
#ifndef HZ_API_CHECK_H
#define HZ_API_CHECK_H

#if defined(HZ_DEBUG) || !defined(NDEBUG)
#include <stdio.h>
#include <stdlib.h>

static inline void hz_api_fail(const char* file, int line, const char* fn, const char* msg) {
  fprintf(stderr, "%s:%d: %s: hz_api_check failed: %s\n", file, line, fn, msg);
  abort();
}
#define HZ_API_CHECKS 1
#define hz_api_check(cond, msg) \
  ((cond) ? (void)0 : hz_api_fail(__FILE__, __LINE__, __func__, (msg)))
#else
#define HZ_API_CHECKS 0
#define hz_api_check(cond, msg) ((void)0)
#endif

#endif /* HZ_API_CHECK_H */
