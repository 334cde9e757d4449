/*
 * bad_plugins.c — plugins that must be refused, one per -D choice:
 *   BAD_ABI    built for another element ABI
 *   NO_SYMBOL  no hze_plugin_entry
 *   DUPLICATE  a type named like a built-in ("spring")
 *   MALFORMED  a type without a declare hook
 */
#include <hertz_element.h>

static int declare(hze_build* b, void** impl) {
  (void)b;
  *impl = 0;
  return 0;
}

#if defined(BAD_ABI)
static const hze_type t = {HZE_ABI_VERSION + 41, "from_the_future", "", 0, 0, 0, 0, declare, 0, 0, 0, 0, 0, 0};
static const hze_type* const types[] = {&t};
__attribute__((visibility("default"))) const hze_plugin hze_plugin_entry = {HZE_ABI_VERSION + 41, 1, types};
#elif defined(NO_SYMBOL)
int hertz_plugin_entry_misspelled = 1;
#elif defined(DUPLICATE)
static const hze_type t = {HZE_ABI_VERSION, "spring", "", 0, 0, 0, 0, declare, 0, 0, 0, 0, 0, 0};
static const hze_type* const types[] = {&t};
HZE_PLUGIN(types);
#elif defined(MALFORMED)
static const hze_type t = {HZE_ABI_VERSION, "no_declare", "", 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
static const hze_type* const types[] = {&t};
HZE_PLUGIN(types);
#endif
