#!/usr/bin/env bash
# install_test.sh BUILD_DIR - `meson install` into a scratch DESTDIR ships
# what a released tool ships: the command and its library, the headers, the
# man page (when help2man is there), bash completion, the studies, the
# gnuplot scripts and the docs; and the installed command runs.
set -u
B="$1"
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
fail=0
n=0
if ! meson install -C "$B" --destdir "$D" --no-rebuild --quiet >"$D.log" 2>&1; then
    echo "FAIL: meson install"; cat "$D.log"; rm -f "$D.log"; exit 1
fi
rm -f "$D.log"
P=$(meson introspect "$B" --buildoptions | python3 -c 'import json,sys; print([o["value"] for o in json.load(sys.stdin) if o["name"]=="prefix"][0])')
R="$D$P"
want() {
    n=$((n + 1))
    local hit
    hit=$(find "$R" -path "$R/$1" 2>/dev/null | head -1)
    [ -n "$hit" ] || { echo "FAIL: not installed: $1"; fail=1; }
}
want "bin/vibroforce"
want "lib*/libvibroforce.so*"
want "include/vibroforce/steady.h"
want "share/bash-completion/completions/vibroforce"
want "share/vibroforce/studies/run-paper.sh"
want "share/vibroforce/studies/ripple_k_b.ini"
want "share/vibroforce/plots/style.gp"
want "share/doc/vibroforce/model.md"
want "share/doc/vibroforce/build.md"
if command -v help2man >/dev/null; then
    want "share/man/man1/vibroforce.1"
    m=$(find "$R" -name vibroforce.1 | head -1)
    n=$((n + 1))
    grep -q 'vibroforce kc' "$m" && grep -q 'permissible' "$m" ||
        { echo "FAIL: the man page lacks the commands' help"; fail=1; }
fi
# the installed command runs against the installed library
lib=$(dirname "$(find "$R" -name 'libvibroforce.so*' | head -1)")
n=$((n + 1))
LD_LIBRARY_PATH="$lib" "$R/bin/vibroforce" onset --json | grep -q '"status": "ok"' ||
    { echo "FAIL: the installed vibroforce does not run"; fail=1; }
[ $fail = 0 ] && echo "$n passed, 0 failed"
exit $fail
