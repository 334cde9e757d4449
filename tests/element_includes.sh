#!/usr/bin/env bash
# The built-in elements are clients of the element API only: each elements/*.c and *.h includes
# system headers, include/hertz_element.h and headers of elements/ itself, nothing else (the
# build gives them include/ and elements/ only; this also keeps out include/'s application
# headers such as hertz.h).  Usage: element_includes.sh SOURCE_DIR
set -euo pipefail
cd "$1/elements"
bad=0
for f in *.c *.h; do
  while IFS= read -r inc; do
    h=${inc#*\"}; h=${h%%\"*}
    if [ "$h" != hertz_element.h ] && [ ! -f "$h" ]; then
      echo "FAIL elements/$f includes \"$h\": elements see only hertz_element.h and elements/"
      bad=1
    fi
  done < <(grep -E '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' "$f" || true)
done
[ "$bad" = 0 ] && echo "elements/: $(ls *.c *.h | wc -l) files include only hertz_element.h and their own headers"
exit "$bad"
