#!/usr/bin/env bash
# pkgconfig_test.sh - the installed library serves a plain C program: install
# the build into a temporary DESTDIR, compile tests/pkgconfig/embed.c with
# the flags of the installed vibroforce.pc alone (pkg-config sees no other
# .pc file, so a Requires on eigen3 or nlopt fails), check that it includes
# no Ceres, Eigen or NLopt header, run it against the installed
# libvibroforce.so and compare its numbers with the CLI's JSON.
# Usage: pkgconfig_test.sh BUILD_DIR EMBED.c VIBROFORCE_CLI CC [B_SANITIZE]
# B_SANITIZE is meson's b_sanitize of the build: a library built with
# AddressSanitizer loads only into a program linked with its runtime, so the
# embedding program is compiled with the same -fsanitize (a user of such a
# build would have to do the same).
set -euo pipefail
build=$1 src=$2 cli=$3 cc=$4 sanitize=${5:-none}
san=()
[ "$sanitize" = none ] || san=("-fsanitize=$sanitize")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
meson install -C "$build" --destdir "$tmp/root" --no-rebuild --quiet >/dev/null
pc=$(find "$tmp/root" -name vibroforce.pc | head -1)
[ -n "$pc" ] || { echo "no vibroforce.pc installed"; exit 1; }
prefix=$(sed -n 's/^prefix=//p' "$pc")
pcflags() { PKG_CONFIG_LIBDIR=$(dirname "$pc") pkg-config --define-variable=prefix="$tmp/root$prefix" "$@" vibroforce; }
cflags=$(pcflags --cflags) libs=$(pcflags --libs)
"$cc" -std=c99 -Wall -Werror "${san[@]}" -H $cflags "$src" $libs -o "$tmp/embed" 2> "$tmp/headers"
if grep -E 'ceres|eigen|nlopt|Eigen' "$tmp/headers"; then
    echo "the umbrella header pulls in the headers above"; exit 1
fi
libdir=$(dirname "$(find "$tmp/root" -name 'libvibroforce.so' | head -1)")
out=$(LD_LIBRARY_PATH=$libdir "$tmp/embed")
ver=$("$cli" --version | head -1 | awk '{print $2}')
json=$("$cli" onset --json)
want_cmin=$(echo "$json" | grep -o '"omega_c_min_rad_s": [^,]*' | awk '{print $2}')
want_onset=$(echo "$json" | grep -o '"omega_onset_rad_s": [^,]*' | awk '{print $2}')
read -r got_ver got_status got_cmin got_onset <<< "$out"
fail=0
[ "$got_ver" = "$ver" ] || { echo "version: embed $got_ver, CLI $ver"; fail=1; }
[ "$got_status" = ok ] || { echo "status: $got_status"; fail=1; }
[ "$got_cmin" = "$want_cmin" ] || { echo "omega_c_min: embed $got_cmin, CLI $want_cmin"; fail=1; }
[ "$got_onset" = "$want_onset" ] || { echo "omega_onset: embed $got_onset, CLI $want_onset"; fail=1; }
[ $fail = 0 ] && echo "1 passed, 0 failed: $out"
exit $fail
