#!/usr/bin/env bash
# exports_test.sh - libvibroforce.so exports the public API and nothing else:
# the dynamic symbols (nm -D) must be exactly tests/exports.txt, and every
# name there must be declared VF_API in include/vibroforce/ (and every VF_API
# declaration exported), so an internal vf_ function or a C++ template
# instance that leaks, and a public one that is lost, both fail.
# Usage: exports_test.sh LIBVIBROFORCE.so EXPORTS.txt INCLUDE_DIR GENERATED_INCLUDE_DIR
set -euo pipefail
lib=$1 list=$2 inc=$3 geninc=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
nm -D --defined-only "$lib" | awk 'NF >= 3 {print $3}' | sort -u > "$tmp/nm"
grep -v '^#' "$list" | sort -u > "$tmp/list"
# the names declared with VF_API (the declaration may continue on the next line)
cat "$inc"/vibroforce/*.h "$geninc"/vibroforce/version.h |
    grep -E '^VF_API ' | grep -oE 'vf_[a-z0-9_]+ *(\(|\[)' | tr -d ' ([' | sort -u > "$tmp/api"
fail=0
if ! diff -u "$tmp/list" "$tmp/nm" > "$tmp/d1"; then
    echo "exported symbols differ from $list (- expected, + exported):"; cat "$tmp/d1"; fail=1
fi
if ! diff -u "$tmp/api" "$tmp/list" > "$tmp/d2"; then
    echo "VF_API declarations differ from $list (- declared, + listed):"; cat "$tmp/d2"; fail=1
fi
n=$(wc -l < "$tmp/nm")
[ "$n" -gt 50 ] || { echo "only $n exported symbols: not the library?"; fail=1; }
[ $fail = 0 ] && echo "1 passed, 0 failed: $n exported symbols, all VF_API"
exit $fail
