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
want "lib*/vibroforce/libvibroforce-ceres.so"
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
    # every command of `vibroforce --help` has its section (uq included)
    for c in $("$B/src/cli/vibroforce" --help | awk '/^Commands:/ { on = 1; next } on && /^  [a-z]/ { print $1 } on && /^$/ { exit }'); do
        n=$((n + 1))
        grep -q "^\.SS vibroforce $c\$" "$m" || { echo "FAIL: the man page has no section for $c"; fail=1; }
    done
    n=$((n + 1))
    grep -q -- '--covariance FILE' "$m" && grep -q 'Usage: vibroforce uq' "$m" ||
        { echo "FAIL: the man page lacks uq's help"; fail=1; }
fi
# bash completion offers the commands and each command's own flags (uq's too)
comp=$(find "$R" -path '*/bash-completion/completions/vibroforce' | head -1)
complete_words() {
    # shellcheck disable=SC1090
    ( source "$comp"; COMP_WORDS=("$B/src/cli/vibroforce" "$@"); COMP_CWORD=$(($# )); _vibroforce
      printf '%s\n' "${COMPREPLY[@]}" )
}
n=$((n + 1))
complete_words u | grep -qx uq || { echo "FAIL: completion does not offer uq"; fail=1; }
n=$((n + 1))
complete_words uq --cov | grep -qx -- --covariance || { echo "FAIL: completion does not offer uq --covariance"; fail=1; }
n=$((n + 1))
complete_words sweep --poi | grep -qx -- --points || { echo "FAIL: completion does not offer sweep --points"; fail=1; }
n=$((n + 1))
complete_words design --rob | grep -qx -- --robust || { echo "FAIL: completion does not offer design --robust"; fail=1; }
n=$((n + 1))
complete_words uq --sampling '' | grep -qx mc || { echo "FAIL: completion of uq --sampling"; fail=1; }
# the installed command runs against the installed library
lib=$(dirname "$(find "$R" -name 'libvibroforce.so*' | head -1)")
n=$((n + 1))
LD_LIBRARY_PATH="$lib" "$R/bin/vibroforce" onset --json | grep -q '"status": "ok"' ||
    { echo "FAIL: the installed vibroforce does not run"; fail=1; }
# and finds its Ceres plugin there (eq 31's solver; SuiteSparse for fit)
n=$((n + 1))
LD_LIBRARY_PATH="$lib" "$R/bin/vibroforce" --version | grep -q 'SuiteSparse available' &&
    LD_LIBRARY_PATH="$lib" "$R/bin/vibroforce" omega --force 0.03 --k 150 --b 0.01 --json |
    grep -q '"status": "ok"' || { echo "FAIL: the installed vibroforce lacks its Ceres plugin"; fail=1; }
[ $fail = 0 ] && echo "$n passed, 0 failed"
exit $fail
