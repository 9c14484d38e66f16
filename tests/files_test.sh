#!/usr/bin/env bash
# files_test.sh - the catalogue of bad input and faults about files (issues
# 12 and 13). Each row of the table runs one command in a fresh folder and
# expects its exit code, a fragment of its message on exactly one stderr
# line, no new file (but those the row allows) and every file that was
# there before byte for byte unchanged (links and FIFOs included). The
# sections after the table need more than one command: resume from damaged
# partial files, two writers, a stuck chain under SIGTERM / SIGINT, out of
# memory, merge and verify of changed files, streams, --json errors and
# temporary files. Faults come from the LD_PRELOAD library FAULT.so
# (tests/fault/fault.c). Usage: files_test.sh VIBROFORCE FAULT.so
set -u
V=$(realpath "$1")
FAULT=$(realpath "$2")
ROOT=$(mktemp -d)
trap 'rm -rf "$ROOT"' EXIT
fail=0
n=0
export V FIX="$ROOT/fix" FAULT
# the fault library must come before the sanitizer runtime in a sanitized build
export ASAN_OPTIONS="${ASAN_OPTIONS:-}:verify_asan_link_order=0"
asan=0
ldd "$V" 2>/dev/null | grep -q libasan && asan=1

# the fixtures: a study of 10 chains of 10 rows, its shards, a study file
mkdir -p "$FIX"
STUDY=(--quantity steady --k lin:10:200:10 --omega lin:1000:1200:10 --b 0.01 --quiet --threads 2)
export STUDY_ARGS="${STUDY[*]}"
"$V" sweep "${STUDY[@]}" --out "$FIX/full.csv" || { echo "FAIL: the reference sweep"; exit 1; }
for i in 1 2 3; do "$V" sweep "${STUDY[@]}" --shard $i/3 --out "$FIX/p$i.csv"; done
printf '[study]\nquantity = steady\n[grid]\nk = 150\nomega = 1050\nb = 0.01\n' >"$FIX/s.ini"

# snapshot DIR: every entry with its type and content (or link target)
snapshot() {
    (cd "$1" && find . -mindepth 1 | LC_ALL=C sort | while read -r f; do
        if [ -L "$f" ]; then echo "$f -> $(readlink "$f")"
        elif [ -p "$f" ]; then echo "$f fifo"
        elif [ -d "$f" ]; then echo "$f dir"
        else echo "$f $(sha256sum <"$f" | cut -c1-16)"; fi
    done)
}

# row RC PATTERN SETUP COMMAND [ALLOWED]: see the top; ALLOWED is a
# pattern (egrep) of new files the command may leave (a resumable partial)
row() {
    local rc="$1" pat="$2" setup="$3" cmd="$4" allowed="${5:-^$}"
    n=$((n + 1))
    local D="$ROOT/c$n"
    mkdir -p "$D"
    (cd "$D" && eval "$setup") || { echo "FAIL: setup of case $n: $setup"; fail=1; return; }
    local before after
    before=$(snapshot "$D")
    (cd "$D" && timeout 60 bash -c "$cmd") >"$ROOT/out.$n" 2>"$ROOT/err.$n"
    local got=$?
    after=$(snapshot "$D")
    local new changed
    new=$(comm -13 <(echo "$before") <(echo "$after") | sed 's/ .*//' | grep -vE "$allowed")
    changed=$(comm -23 <(echo "$before") <(echo "$after"))
    if [ "$got" != "$rc" ] || ! grep -qE -- "$pat" "$ROOT/err.$n" ||
        [ "$(wc -l <"$ROOT/err.$n")" != 1 ] || [ -n "$new" ] || [ -n "$changed" ]; then
        echo "FAIL: case $n: $cmd -> rc $got (want $rc)"
        sed 's/^/    stderr: /' "$ROOT/err.$n"
        echo "    want /$pat/ on one line${new:+; new files: $new}${changed:+; changed: $changed}"
        fail=1
    fi
}

export BIG="--quantity steady --k log:10:20000:100 --omega lin:980:1250:400 --b log:0.001:1:10 --quiet"
export A128=$(printf 'a%.0s' $(seq 128)) FAULT
while IFS= read -r line; do
    [[ "$line" =~ ^[[:space:]]*(#|$) ]] && continue
    IFS=$'\t' read -r rc pat setup cmd allowed <<<"${line//  ::  /$'\t'}"
    row "$rc" "$pat" "$setup" "$cmd" "${allowed:-^$}"
done <<'EOF'
# RC  ::  MESSAGE FRAGMENT (egrep)  ::  SETUP  ::  COMMAND  ::  NEW FILES ALLOWED (egrep)
# inputs that are not regular files, too big, missing
2  ::  params file '/dev/zero' is a character device, not a regular file  ::  :  ::  $V simulate --params /dev/zero --out out.csv
2  ::  study file '/dev/zero' is a character device  ::  :  ::  $V sweep --study /dev/zero --out out.csv
2  ::  params file 'p.fifo' is a pipe  ::  mkfifo p.fifo  ::  $V steady --params p.fifo
2  ::  study file 's.fifo' is a pipe  ::  mkfifo s.fifo  ::  $V sweep --study s.fifo --out out.csv
2  ::  params file '.' is a folder  ::  :  ::  $V steady --params .
2  ::  is 1048577 bytes, more than the 1048576  ::  head -c 1048577 /dev/zero | tr '\0' ';' >big.ini  ::  $V steady --params big.ini
1  ::  cannot open params file 'nope.ini': No such file  ::  :  ::  $V steady --params nope.ini --k 150 --b 0.01 --omega 1050
1  ::  cannot open params file 'nope.ini'  ::  :  ::  $V sweep --params nope.ini --quantity onset --out out.csv
1  ::  cannot open study file 'nope.ini'  ::  :  ::  $V sweep --study nope.ini --out out.csv
# INI strictness (ini_file.h)
2  ::  p.ini:1: a NUL byte at column 1  ::  printf '\0[platform]\nM = 0.12\n' >p.ini  ::  $V steady --params p.ini
2  ::  p.ini:1: a NUL byte  ::  head -c 64 /dev/zero >p.ini  ::  $V steady --params p.ini
2  ::  p.ini:2: unknown key 'foo' in section \[platform\]  ::  printf '\357\273\277[platform]\nfoo = 1\n' >p.ini  ::  $V steady --params p.ini
2  ::  p.ini:1: unknown section \[platfrom\]  ::  printf '\357\273\277[platfrom]\nM = 0.12\n' >p.ini  ::  $V steady --params p.ini
2  ::  p.ini:1: unknown section \[platfrom\]  ::  printf '[platfrom]\nM = 0.12\n' >p.ini  ::  $V steady --params p.ini
2  ::  p.ini:2: expected 'key = value'.*':' does not separate  ::  printf '[platform]\nM: 0.12\n' >p.ini  ::  $V steady --params p.ini
2  ::  p.ini:3: key 'M' given twice in section \[platform\]  ::  printf '[platform]\nM = 0.12\nM = 0.12\n' >p.ini  ::  $V steady --params p.ini
2  ::  p.ini:2: control character 0x1b at column 8  ::  printf '[platform]\nM = 0.1\0332\n' >p.ini  ::  $V steady --params p.ini
2  ::  p.ini:2: control character 0x0d  ::  printf '[platform]\nM = 0.\r12\n' >p.ini  ::  $V steady --params p.ini
2  ::  p.ini:1: text after '\]'  ::  printf '[platform] x\nM = 0.12\n' >p.ini  ::  $V steady --params p.ini
2  ::  p.ini:1: '\[' without '\]'  ::  printf '[platform\nM = 0.12\n' >p.ini  ::  $V steady --params p.ini
2  ::  p.ini:2: a value without a key  ::  printf '[platform]\n= 0.12\n' >p.ini  ::  $V steady --params p.ini
2  ::  p.ini:2: key 'M' is outside any section  ::  printf '; model\nM = 0.12\n' >p.ini  ::  $V steady --params p.ini
2  ::  s.ini:4: \[design\] applies to quantity design only, and this study's is steady  ::  printf '[study]\nquantity = steady\n[design]\nmargin = 0.5\n' >s.ini  ::  $V sweep --study s.ini --out out.csv
2  ::  s.ini:4: \[design\] applies to quantity design only, and this study's is kc \(--quantity\)  ::  printf '[study]\nquantity = design\n[design]\nmargin = 0.5\n' >s.ini  ::  $V sweep --study s.ini --quantity kc --out out.csv
# strings that reach a file: no control characters, nothing cut
2  ::  s.ini:2: control character 0x1b at column 9  ::  printf '[study]\nname = a\033b\nquantity = onset\n' >s.ini  ::  $V sweep --study s.ini --out out.csv
2  ::  --name: control character 0x0a at position 2  ::  :  ::  $V sweep --quantity onset --name "$(printf 'x\n0,1,2')" --out out.csv
2  ::  --name: control character 0x09  ::  :  ::  $V sweep --quantity onset --name "$(printf 'x\ty')" --out out.csv
2  ::  --name: 128 characters, more than 127  ::  :  ::  $V sweep --quantity onset --name $A128 --out out.csv
2  ::  s.ini:2: \[study\] name: 128 characters, more than 127  ::  printf '[study]\nname = %s\nquantity = onset\n' $A128 >s.ini  ::  $V sweep --study s.ini --out out.csv
# outputs refused before any work (the runs would take minutes)
2  ::  --out: an empty output path  ::  :  ::  $V simulate --cycles 100000000 --out ''
2  ::  --out: 'd/' ends in '/'  ::  mkdir d  ::  $V simulate --cycles 100000000 --out d/
2  ::  --out: 'd' is a folder  ::  mkdir d  ::  $V simulate --cycles 100000000 --out d
2  ::  --out: 'd' is a folder  ::  mkdir d  ::  $V sweep $BIG --out d
1  ::  cannot create 'no/such/x.csv': No such file  ::  :  ::  $V simulate --cycles 100000000 --out no/such/x.csv
1  ::  cannot create 'no/such/x.csv.partial': No such file  ::  :  ::  $V sweep $BIG --out no/such/x.csv
2  ::  --out: 'link.csv' is a symbolic link to nothing  ::  ln -s nowhere link.csv  ::  $V simulate --cycles 100000000 --out link.csv
2  ::  --out: 'p.ini' is the input 'p.ini'  ::  printf '[manipulator]\nk = 150\n' >p.ini  ::  $V simulate --params p.ini --cycles 100000000 --out p.ini
2  ::  --out: 'l.ini' is the input 'p.ini'  ::  printf '[manipulator]\nk = 150\n' >p.ini; ln -s p.ini l.ini  ::  $V simulate --params p.ini --cycles 100000000 --out l.ini
2  ::  --out: 's.ini' is the input 's.ini'  ::  cp $FIX/s.ini .  ::  $V sweep --study s.ini --out s.ini
2  ::  'x.partial' is the input 'x.partial'  ::  cp $FIX/s.ini x.partial  ::  $V sweep --study x.partial --out x
2  ::  'part.csv' is the input 'part.csv'  ::  cp $FIX/full.csv part.csv  ::  $V merge part.csv part.csv
2  ::  'link.csv' is the input 'part.csv'  ::  cp $FIX/full.csv part.csv; ln -s part.csv link.csv  ::  $V merge link.csv part.csv
2  ::  --resume needs a file to continue  ::  :  ::  $V sweep $STUDY_ARGS --out - --resume
# planted links and files next to the output are never followed or taken
2  ::  'out.csv.partial' is a symbolic link: refusing  ::  echo secret >elsewhere; ln -s elsewhere out.csv.partial  ::  $V sweep $STUDY_ARGS --out out.csv
2  ::  'out.csv.partial' is a symbolic link: refusing  ::  echo secret >elsewhere; ln -s elsewhere out.csv.partial  ::  $V sweep $STUDY_ARGS --out out.csv --resume
2  ::  'out.csv.partial.sums' is not a regular file  ::  echo secret >elsewhere; ln -s elsewhere out.csv.partial.sums  ::  $V sweep $STUDY_ARGS --out out.csv
2  ::  'out.csv.partial' is not a regular file  ::  mkfifo out.csv.partial  ::  $V sweep $STUDY_ARGS --out out.csv --resume
2  ::  'out.csv.partial' exists \(an interrupted run\): continue it with --resume  ::  head -20 $FIX/full.csv >out.csv.partial  ::  $V sweep $STUDY_ARGS --out out.csv
2  ::  refusing to resume: 'out.csv.partial' is not a partial run of this study  ::  head -20 $FIX/full.csv >out.csv.partial  ::  $V sweep $STUDY_ARGS --b 0.02 --out out.csv --resume
2  ::  refusing to resume: 'out.csv.partial' is not a partial run of this study  ::  echo junk >out.csv.partial  ::  $V sweep $STUDY_ARGS --out out.csv --resume
# full disks and devices
1  ::  simulate: writing '/dev/full' failed: No space left on device  ::  :  ::  $V simulate --cycles 100 --out /dev/full
1  ::  sweep: writing '/dev/full' failed: No space left on device  ::  :  ::  $V sweep $STUDY_ARGS --out /dev/full
1  ::  merge: writing '/dev/full' failed: No space left on device  ::  cp $FIX/full.csv part.csv  ::  $V merge /dev/full part.csv
1  ::  simulate: writing 'out.csv' failed: File too large  ::  :  ::  ulimit -f 8; $V simulate --cycles 20000 --out out.csv
1  ::  sweep: writing '.*out.csv.partial' failed: File too large; continue with --resume  ::  :  ::  ulimit -f 64; $V sweep $BIG --threads 2 --out out.csv  ::  out.csv.partial
1  ::  merge: writing 'out.csv' failed: File too large  ::  cp $FIX/full.csv part.csv  ::  ulimit -f 8; $V merge out.csv part.csv
# merge: missing, changed, cut and foreign parts
1  ::  merge: cannot open 'nope.csv': No such file  ::  :  ::  $V merge out.csv $FIX/p1.csv nope.csv
2  ::  merge: 'p2.csv': its rows do not match its end line  ::  cp $FIX/p?.csv .; sed -i '20s/,ok,/,detaches,/' p2.csv  ::  $V merge out.csv p1.csv p2.csv p3.csv
2  ::  merge: 'p2.csv': its rows do not match its end line  ::  cp $FIX/p?.csv .; sed -i '15s/\(,[0-9]\)/\17/' p2.csv  ::  $V merge out.csv p1.csv p2.csv p3.csv
2  ::  merge: 'p2.csv' ends before its row 40  ::  cp $FIX/p?.csv .; head -n 18 p2.csv >t; mv t p2.csv  ::  $V merge out.csv p1.csv p2.csv p3.csv
2  ::  merge: 'p2.csv': row 32: control character 0x0d  ::  cp $FIX/p?.csv .; sed -i '11s/$/\r/' p2.csv  ::  $V merge out.csv p1.csv p2.csv p3.csv
2  ::  merge: 'p2.csv': row 32 expected, found a line starting '32x'  ::  cp $FIX/p?.csv .; sed -i '11s/^32,/32x,/' p2.csv  ::  $V merge out.csv p1.csv p2.csv p3.csv
2  ::  merge: 'p2.csv': row 32 has 5 fields  ::  cp $FIX/p?.csv .; sed -i '11s/^\(\([^,]*,\)\{4\}[^,]*\).*/\1/' p2.csv  ::  $V merge out.csv p1.csv p2.csv p3.csv
2  ::  merge: 'p3.csv' has no end line after its row 99  ::  cp $FIX/p?.csv .; sed -i '$d' p3.csv  ::  $V merge out.csv p1.csv p2.csv p3.csv
2  ::  merge: 'p3.csv' goes on after its end line  ::  cp $FIX/p?.csv .; echo extra >>p3.csv  ::  $V merge out.csv p1.csv p2.csv p3.csv
2  ::  merge: rows 30..59 are missing \(between 'p1.csv' and 'p3.csv'\)  ::  cp $FIX/p?.csv .  ::  $V merge out.csv p1.csv p3.csv
2  ::  merge: row 30 is in more than one part  ::  cp $FIX/p?.csv .  ::  $V merge out.csv p1.csv p2.csv p2.csv p3.csv
2  ::  merge: 'full.csv' and 'other.csv' come from different studies  ::  cp $FIX/full.csv .; $V sweep $STUDY_ARGS --b 0.02 --out other.csv  ::  $V merge out.csv full.csv other.csv
2  ::  merge: 'f.csv' is not a vibroforce sweep file  ::  echo 'a,b' >f.csv  ::  $V merge out.csv f.csv
2  ::  merge: 'd' is a folder  ::  mkdir d  ::  $V merge out.csv d
# a study's identity covers every value: these lists differ in their 20th value only
2  ::  come from different studies  ::  $V sweep --quantity steady --k $(seq -s, 10 10 200) --omega 1050 --b 0.01 --out a.csv; $V sweep --quantity steady --k $(seq -s, 10 10 190),201 --omega 1050 --b 0.01 --out b.csv  ::  $V merge out.csv a.csv b.csv
# threads, memory
1  ::  sweep: cannot start worker threads: Resource temporarily unavailable  ::  :  ::  VF_FAULT=nothreads LD_PRELOAD=$FAULT $V sweep $STUDY_ARGS --out out.csv
1  ::  sweep: out of memory at row 30; continue with --resume \('.*out.csv.partial' holds rows 0..29\)  ::  :  ::  VF_FAULT=nomem:3 LD_PRELOAD=$FAULT $V sweep $STUDY_ARGS --out out.csv  ::  out.csv.partial
1  ::  sweep: out of memory at row 30; 'stdout' holds rows 0..29 and no end line  ::  :  ::  VF_FAULT=nomem:3 LD_PRELOAD=$FAULT $V sweep $STUDY_ARGS --out - >/dev/null
# verify: bad usage and files that are not sweep files
2  ::  verify: 'f.csv' is not a vibroforce sweep file  ::  echo 'a,b' >f.csv  ::  $V verify f.csv
1  ::  verify: cannot open 'nope.csv'  ::  :  ::  $V verify nope.csv
2  ::  --sample: 'x' is not an integer  ::  :  ::  $V verify $FIX/full.csv --sample x
EOF

check() { n=$((n + 1)); if ! eval "$1"; then echo "FAIL: $2"; fail=1; fi; }
cd "$ROOT"
L=10 # rows per chain of the fixture study

# --- resume from damaged partial files: every kind of damage is seen,
# named, and recomputed; the result is the bytes of an uninterrupted run
VF_FAULT=nomem:6 LD_PRELOAD=$FAULT "$V" sweep "${STUDY[@]}" --out "$ROOT/r.csv" 2>/dev/null
check '[ -f r.csv.partial ] && [ "$(grep -vc "^#" r.csv.partial)" = 61 ]' "a partial file of 6 chains"
cp r.csv.partial good.partial
cp r.csv.partial.sums good.sums
resume_case() { # NAME DAMAGE WANT-IN-WARNING
    local name="$1" want="$3"
    cp good.partial r.csv.partial
    cp good.sums r.csv.partial.sums
    eval "$2"
    "$V" sweep "${STUDY[@]}" --out r.csv --resume 2>"err.r"
    local rc=$?
    check '[ $rc = 0 ] && cmp -s r.csv "$FIX/full.csv" && [ "$(wc -l <err.r)" = $([ -n "$want" ] && echo 1 || echo 0) ] &&
        { [ -z "$want" ] || grep -qE -- "$want" err.r; }' \
        "resume with $name: rc $rc, stderr $(cat err.r)"
    rm -f r.csv r.csv.partial r.csv.partial.sums
}
resume_case "no damage" ':' ''
resume_case "a changed status" 'sed -i "25s/,ok,/,detaches,/" r.csv.partial' "rows 10..19 \(chain 1\) do not match their checksum; recomputing from row 10"
resume_case "an inserted digit" 'sed -i "40s/\(,[0-9]\)/\17/" r.csv.partial' "rows 30..39 \(chain 3\) do not match"
resume_case "a short row" 'sed -i "20s/^\(\([^,]*,\)\{4\}[^,]*\).*/\1/" r.csv.partial' "row 12 has 5 fields, the column line [0-9]+"
resume_case "garbage after an index" 'sed -i "30s/^22,/22x,/" r.csv.partial' "row 22 expected, found a line starting '22x'"
resume_case "a CRLF row" 'sed -i "33s/\$/\r/" r.csv.partial' "row 25: control character 0x0d"
resume_case "a changed record" 'printf 0 | dd of=r.csv.partial.sums bs=1 seek=$((17 * 4)) conv=notrunc 2>/dev/null' "chain 4\) do not match"
resume_case "no records file" 'rm r.csv.partial.sums' "its checksum records are missing; recomputing from row 0"
resume_case "a torn last row" 'truncate -s -7 r.csv.partial' ''
resume_case "a torn header" 'head -c 100 good.partial >r.csv.partial' ''
resume_case "an empty partial file" ': >r.csv.partial; rm r.csv.partial.sums' ''
resume_case "rows past its end" 'grep -v "^# end" "$FIX/full.csv" >r.csv.partial; sed -n 8,9p "$FIX/full.csv" >>r.csv.partial; rm r.csv.partial.sums' "checksum records are missing"
for seed in 1 2 3 4 5 6; do
    resume_case "random byte flips ($seed)" "python3 -c '
import random, sys
random.seed($seed); d = bytearray(open(\"r.csv.partial\", \"rb\").read())
for _ in range(3):
    i = random.randrange(1500, len(d)); d[i] ^= 1 << random.randrange(8)
open(\"r.csv.partial\", \"wb\").write(bytes(d))'" "do not match|expected|control|fields|incomplete|past|more after"
done
# an empty or header-only partial file is a fresh start without --resume too
: >r.csv.partial
"$V" sweep "${STUDY[@]}" --out r.csv 2>err.r; rc=$?
check '[ $rc = 0 ] && cmp -s r.csv "$FIX/full.csv"' "plain run over an empty partial file (rc $rc: $(cat err.r))"
rm -f r.csv*
head -7 "$FIX/full.csv" >r.csv.partial
"$V" sweep "${STUDY[@]}" --out r.csv 2>err.r; rc=$?
check '[ $rc = 0 ] && cmp -s r.csv "$FIX/full.csv"' "plain run over a header-only partial file (rc $rc: $(cat err.r))"
rm -f r.csv*
# a complete partial file whose records are gone (a crash before the rename)
cp "$FIX/full.csv" r.csv.partial
"$V" sweep "${STUDY[@]}" --out r.csv --resume 2>err.r; rc=$?
check '[ $rc = 0 ] && cmp -s r.csv "$FIX/full.csv" && [ ! -s err.r ]' "resume of a complete partial file (rc $rc: $(cat err.r))"
rm -f r.csv*

# --- out of memory in a chain: exit 1, the rows before it kept, resumable
VF_FAULT=nomem:4 LD_PRELOAD=$FAULT "$V" sweep "${STUDY[@]}" --out m.csv 2>err.m; rc=$?
check '[ $rc = 1 ] && grep -q "out of memory at row 40" err.m && [ "$(grep -vc "^#" m.csv.partial)" = 41 ]' "out of memory in chain 4 (rc $rc)"
"$V" sweep "${STUDY[@]}" --out m.csv --resume; rc=$?
check '[ $rc = 0 ] && cmp -s m.csv "$FIX/full.csv"' "resume after out of memory"
if [ $asan = 0 ]; then
    rm -f v.csv*
    (ulimit -v 300000; timeout -s KILL 120 "$V" sweep $BIG --threads 64 --out v.csv 2>err.v); rc=$?
    check '[ $rc = 0 ] || { [ $rc = 1 ] && grep -q "out of memory" err.v && [ -f v.csv.partial ]; }' \
        "ulimit -v 300000 with 64 threads: rc $rc (want 0, or 1 with 'out of memory' and the partial kept): $(cat err.v)"
fi

# --- one writer per output; a stuck chain does not stop SIGTERM / SIGINT
for sig in TERM INT; do
    rm -f w.csv*
    VF_FAULT=stall:5 LD_PRELOAD=$FAULT "$V" sweep "${STUDY[@]}" --out w.csv 2>err.w &
    pid=$!
    for _ in $(seq 50); do [ "$(grep -vc '^#' w.csv.partial 2>/dev/null)" = 51 ] && break; sleep 0.1; done
    "$V" sweep "${STUDY[@]}" --out w.csv 2>err.2; rc2=$?
    "$V" sweep "${STUDY[@]}" --out w.csv --resume 2>err.3; rc3=$?
    check '[ $rc2 = 1 ] && [ $rc3 = 1 ] && grep -q "being written by another vibroforce run (pid $pid)" err.2 && grep -q "(pid $pid)" err.3' \
        "a second writer ($rc2, $rc3): $(cat err.2 err.3)"
    t0=$(date +%s)
    kill -$sig $pid
    wait $pid; rc=$?
    dt=$(($(date +%s) - t0))
    want=$([ $sig = TERM ] && echo 143 || echo 130)
    check '[ $rc = $want ] && [ $dt -le 10 ] && grep -q "interrupted by SIG$sig after 50 of 100 rows; continue with --resume" err.w' \
        "SIG$sig with chain 5 stuck: rc $rc in $dt s: $(cat err.w)"
    "$V" sweep "${STUDY[@]}" --out w.csv --resume; rc=$?
    check '[ $rc = 0 ] && cmp -s w.csv "$FIX/full.csv" && ! ls w.csv.* >/dev/null 2>&1' "resume after SIG$sig with a stuck chain"
done
# a partial file of a study whose k list differs after 13 values is another's
"$V" sweep --quantity steady --k "$(seq -s, 10 10 200)" --omega 1050 --b 0.01 --quiet --out id.csv
mv id.csv id2.csv.partial
"$V" sweep --quantity steady --k "$(seq -s, 10 10 190),201" --omega 1050 --b 0.01 --quiet --out id2.csv --resume 2>err.i; rc=$?
check '[ $rc = 2 ] && grep -q "not a partial run of this study" err.i' "resume across studies that differ in their 20th k (rc $rc)"

# --- verify
"$V" verify "$FIX/full.csv" >out.v; rc=$?
check '[ $rc = 0 ] && grep -q "verified: 100 rows (0..99), checksum ok; 100 rows recomputed in 10 chains, 0 differ" out.v' "verify a good file: $(cat out.v)"
"$V" verify "$FIX/p2.csv" --sample 2 >out.v; rc=$?
check '[ $rc = 0 ] && grep -q "verified: 30 rows (30..59), checksum ok; 20 rows recomputed in 2 chains" out.v' "verify a shard: $(cat out.v)"
VF_FAULT=alter:7 LD_PRELOAD=$FAULT "$V" sweep "${STUDY[@]}" --out alt.csv
"$V" verify alt.csv --sample all >out.v; rc=$?
check '[ $rc = 3 ] && [ "$(grep -c "^row .* differs" out.v)" = 1 ] && grep -q "^row 70 differs" out.v && grep -q "checksum ok; 100 rows recomputed in 10 chains, 1 differ" out.v' \
    "verify a file with one wrong row (its checksum right): rc $rc: $(cat out.v)"
sed '20s/,ok,/,detaches,/' "$FIX/full.csv" >chg.csv
"$V" verify chg.csv --sample 0 >out.v; rc=$?
check '[ $rc = 3 ] && grep -q "its rows do not match the checksum of its end line" out.v' "verify a changed row: $(cat out.v)"
sed '4s/M_kg=0.12 /M_kg=0.13 /' "$FIX/full.csv" >hdr.csv
"$V" verify hdr.csv >out.v; rc=$?
check '[ $rc = 3 ] && grep -q "its header line 6 is not what its own study gives" out.v' "verify an edited header: rc $rc $(cat out.v)"
sed '1s/0\.1\.0/0.0.9/' "$FIX/full.csv" >ver.csv
"$V" verify ver.csv >out.v 2>err.v; rc=$?
check '[ $rc = 2 ] && grep -q "written by vibroforce 0.0.9" err.v' "verify another version's file: rc $rc $(cat err.v)"
head -n -1 "$FIX/full.csv" >cut.csv
"$V" verify cut.csv --sample 0 >out.v; rc=$?
check '[ $rc = 3 ] && grep -q "it has no end line" out.v' "verify a cut file: $(cat out.v)"

# --- streams and links: written through, never replaced
"$V" sweep "${STUDY[@]}" --out - >stream.csv; rc=$?
check '[ $rc = 0 ] && cmp -s stream.csv "$FIX/full.csv"' "sweep --out - gives the file's bytes"
"$V" sweep "${STUDY[@]}" --out /dev/stdout >devout.csv; rc=$?
check '[ $rc = 0 ] && cmp -s devout.csv "$FIX/full.csv" && [ -L /dev/stdout ]' "sweep --out /dev/stdout"
"$V" merge - "$FIX/p3.csv" "$FIX/p1.csv" "$FIX/p2.csv" | cmp -s - "$FIX/full.csv"
check '[ ${PIPESTATUS[0]} = 0 ]' "merge - to a pipe"
"$V" simulate --cycles 30 --tail-cycles 5 --samples-per-cycle 4 --out tr.csv >sum1.txt
"$V" simulate --cycles 30 --tail-cycles 5 --samples-per-cycle 4 --out - >tr2.csv 2>sum2.txt; rc=$?
check '[ $rc = 0 ] && cmp -s tr.csv tr2.csv && cmp -s sum1.txt sum2.txt' "simulate --out -: the trace on stdout, the summary on stderr"
"$V" sweep "${STUDY[@]}" --out /dev/null; rc=$?
check '[ $rc = 0 ] && [ -c /dev/null ]' "sweep --out /dev/null"
echo old >target.csv
ln -s target.csv link.csv
"$V" sweep "${STUDY[@]}" --out link.csv; rc=$?
check '[ $rc = 0 ] && [ -L link.csv ] && cmp -s target.csv "$FIX/full.csv" && ! ls target.csv.* >/dev/null 2>&1' "sweep --out LINK replaces the target, keeps the link"
mkfifo pipe.csv
cat pipe.csv >frompipe.csv &
"$V" sweep "${STUDY[@]}" --out pipe.csv; rc=$?
wait
check '[ $rc = 0 ] && [ -p pipe.csv ] && cmp -s frompipe.csv "$FIX/full.csv"' "sweep --out FIFO writes through"

# --- --json: every failure is one JSON object on stdout
json_case() { # RC STATUS ARGS...
    local rc="$1" st="$2"
    shift 2
    "$V" "$@" >out.j 2>/dev/null
    local got=$?
    check '[ $got = $rc ] && [ "$(wc -l <out.j)" = 1 ] && grep -q "^{\"status\": \"$st\", \"message\": \".*\"}$" out.j' \
        "--json error of $*: rc $got, stdout $(cat out.j)"
}
json_case 2 invalid_input steady --k abc --b 0.01 --omega 1050 --json
json_case 1 io_error steady --params nope.ini --json
json_case 2 invalid_input steady --params /dev/zero --json
json_case 1 io_error simulate --cycles 10 --tail-cycles 1 --out /dev/full --json
json_case 2 invalid_input onset --omega 1300 --json
json_case 2 invalid_input steady --k "$(printf '1\n2')" --b 0.01 --omega 1050 --json
check 'grep -qF "1\\\\x0a2" out.j' "a control character in a JSON message is shown escaped"

# --- temporary files do not outlive an interrupted simulate or merge
mkdir -p tmpdir
"$V" simulate --cycles 100000000 --out tmpdir/t.csv &
pid=$!
for _ in $(seq 50); do ls tmpdir/t.csv.tmp-* >/dev/null 2>&1 && break; sleep 0.1; done
kill -INT $pid
wait $pid; rc=$?
check '[ $rc = 130 ] && [ -z "$(ls tmpdir)" ]' "simulate interrupted: rc $rc, left: $(ls tmpdir)"
mkfifo part.fifo
(head -n 20 "$FIX/p2.csv"; sleep 30) >part.fifo &
feeder=$!
"$V" merge tmpdir/m.csv "$FIX/p1.csv" part.fifo "$FIX/p3.csv" &
pid=$!
for _ in $(seq 50); do ls tmpdir/m.csv.tmp-* >/dev/null 2>&1 && break; sleep 0.1; done
kill -TERM $pid
wait $pid; rc=$?
kill $feeder 2>/dev/null
check '[ $rc = 143 ] && [ -z "$(ls tmpdir)" ]' "merge interrupted: rc $rc, left: $(ls tmpdir)"

# --- nothing cut: a range of 130 zeros is still 0.01
z=$(printf '0%.0s' $(seq 130))
"$V" design --force 0.03 --b-range "1.${z}e-2:1.${z}e-2" --json >out.d; rc=$?
check '[ $rc = 0 ] && grep -q "\"b_n_s_per_m\": 0.01," out.d' "design --b-range with 130 zeros: rc $rc $(cut -c1-200 out.d)"

# --- a full disk then room again: the partial file resumes
rm -f f.csv*
(ulimit -f 64; "$V" sweep $BIG --threads 2 --out f.csv 2>/dev/null)
(ulimit -f 400; "$V" sweep $BIG --threads 2 --out f.csv --resume 2>/dev/null)
check '[ -f f.csv.partial ] && [ "$(grep -vc "^#" f.csv.partial)" -gt 1000 ]' "the partial file grows over two full disks"

[ $fail = 0 ] && echo "files: $n checks passed"
exit $fail
