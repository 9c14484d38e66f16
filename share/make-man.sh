#!/usr/bin/env bash
# make-man.sh VIBROFORCE OUT.1 - the man page vibroforce(1), made by help2man
# from `vibroforce --help` and `--version`, with every command's own --help
# as a section, so that the page and the help cannot disagree.
set -euo pipefail
V="$1"
OUT="$2"
inc=$(mktemp)
trap 'rm -f "$inc"' EXIT
{
    echo "[COMMANDS]"
    for c in $("$V" --help | awk '/^Commands:/ { on = 1; next } on && /^  [a-z]/ { print $1 } on && /^$/ { exit }'); do
        echo ".SS vibroforce $c"
        echo ".nf"
        "$V" "$c" --help | sed 's/\\/\\\\/g; s/^\./\\\&./'
        echo ".fi"
    done
    echo "[SEE ALSO]"
    echo "The model: share/doc/vibroforce/model.md; the studies and figures of the paper:"
    echo "share/vibroforce/studies/run-paper.sh."
} >"$inc"
help2man --no-info --no-discard-stderr --name "design the manipulator of a vibration-driven microrobot" \
    --include "$inc" --output "$OUT" "$V"
