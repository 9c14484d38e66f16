#!/usr/bin/env bash
# make_corpus.sh - writes the seed corpus of the fuzz targets (fuzz/corpus/)
# with the tool itself: INI files, study files, grid specs, and sweep files
# finished, sharded and interrupted (with their checksum records).
# Usage: fuzz/make_corpus.sh BUILD_DIR   (a build with tests/libvffault.so)
set -euo pipefail
cd "$(dirname "$0")/.."
B=$(realpath "$1")
V=$B/src/cli/vibroforce
C=fuzz/corpus
rm -rf "$C"
mkdir -p "$C"/ini "$C"/study "$C"/grid "$C"/csv
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

# INI: the model files of the repository, and the forms the rules name
for f in studies/*.ini; do
    if grep -q '^\[study\]' "$f"; then cp "$f" "$C/study/"; else cp "$f" "$C/ini/"; fi
done
printf '\357\273\277[platform]\r\nM = 0.12 ; kg\r\n# comment\r\n[manipulator]\r\n  k = 150\r\nb=0.01\r\n' >"$C/ini/bom_crlf.ini"
printf '[platform]\nmu_forward = 0.4\nmu_backward = 0.6\n[object]\nmass = 0.001\nmu = 0.3\n' >"$C/ini/friction.ini"
printf '[study]\nname = tiny\nquantity = kc\n[grid]\nomega = lin:1000:1200:3\nb = 0.01,0.1\n[solver]\nresidual_tol = 1e-9\nmax_iterations = 80\n' >"$C/study/kc.ini"
printf '[study]\nquantity = design\n[grid]\nforce = 0.02,0.03\nmargin = 0.2\n[design]\nb-range = 1e-4:0.1\nminimize = omega\nstarts = 2\n' >"$C/study/design.ini"
printf '[study]\nquantity = omega\n[grid]\nforce = log:0.01:0.05:3\nk = 150\nb = 0.01\n[platform]\nmu = 0.4\n' >"$C/study/omega.ini"

# grid specs and ranges
i=0
for g in 150 1,2,3 lin:10:200:10 log:1e-3:1:5 lin:1:1:1 1e-4:0.1 0.01:0.01 log:1:1e6:1000000000 \
    -1,0,1 1e308,1e-308 lin:0:1:0 log:-1:1:2 '' ':' 'lin::' 1,,2; do
    i=$((i + 1))
    printf '%s' "$g" >"$C/grid/g$i"
done

# sweep files: the first byte says how fuzz_csv reads them (odd: finished)
odd() { { printf '\001'; cat "$1"; } >"$C/csv/$2"; }
"$V" sweep --quantity steady --k lin:10:200:3 --omega 1000,1100,1200 --b 0.01 --quiet --out "$T/s.csv"
odd "$T/s.csv" steady
"$V" sweep --quantity steady --k lin:10:200:3 --omega 1000,1100,1200 --b 0.01 --quiet --shard 2/3 --out "$T/p.csv"
odd "$T/p.csv" shard
"$V" sweep --quantity kc --omega lin:1000:1200:3 --b 0.01 --quiet --out "$T/k.csv"
odd "$T/k.csv" kc
"$V" sweep --quantity onset --object-mass 0,0.001 --quiet --out "$T/o.csv"
odd "$T/o.csv" onset
"$V" sweep --quantity design --force 0.03 --margin 0.2 --quiet --out "$T/d.csv"
odd "$T/d.csv" design
# partial files with their records: even first byte, the records' length
# (2 bytes, little-endian), the records, the partial file
even() {
    local sl
    sl=$(stat -c %s "$1.sums")
    { printf '\000'; printf "\\$(printf %03o $((sl % 256)))\\$(printf %03o $((sl / 256)))"; cat "$1.sums" "$1"; } >"$C/csv/$2"
}
for c in 1 2; do
    rm -f "$T"/q.csv*
    VF_FAULT=nomem:$c LD_PRELOAD="$B/tests/libvffault.so" "$V" sweep --quantity steady \
        --k lin:10:200:3 --omega 1000,1100,1200 --b 0.01 --quiet --out "$T/q.csv" 2>/dev/null || true
    even "$T/q.csv.partial" "partial$c"
done
grep -v '^# end' "$T/s.csv" >"$T/rows.partial"
: >"$T/rows.partial.sums"
even "$T/rows.partial" partial_no_records
cp "$T/s.csv" "$T/done.partial"
: >"$T/done.partial.sums"
even "$T/done.partial" partial_complete
echo "corpus: $(find "$C" -type f | wc -l) files in $C"
