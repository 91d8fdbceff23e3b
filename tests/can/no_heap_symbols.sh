#!/usr/bin/env bash
# robogan_can must not allocate, throw or use RTTI: its object code may not reference operator
# new, malloc and friends, the exception runtime or typeinfo.
set -u
lib=${1:?usage: no_heap_symbols.sh librobogan_can.a}
command -v nm >/dev/null || { echo "no_heap_symbols: nm not found: install binutils"; exit 1; }
# nm's own failure (no such file, not an archive) must not read as "no symbols".
undefined=$(nm -u --format=just-symbols "$lib") || { echo "no_heap_symbols: nm could not read $lib"; exit 1; }
[ -n "$undefined" ] || { echo "no_heap_symbols: $lib references no symbols at all: not the CAN library?"; exit 1; }
bad=$(printf '%s\n' "$undefined" | grep -E '^(_Znw|_Zna|malloc$|calloc$|realloc$|free$|aligned_alloc$|posix_memalign$|__cxa_throw$|__cxa_allocate_exception$|__cxa_begin_catch$|_ZTI|_ZTS|__dynamic_cast$)' | sort -u)
if [ -n "$bad" ]; then echo "no_heap_symbols: $lib references:"; echo "$bad"; exit 1; fi
echo "no_heap_symbols: $(basename "$lib"): no allocation, exception or RTTI symbols; 1 passed, 0 failed"
