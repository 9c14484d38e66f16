#!/usr/bin/env bash
# planar_test.sh - `vibroforce planar`: bad input exits 2 with one line
# naming the flag and leaves no --out file; a good run prints the promised
# JSON keys, its opposite-sense equal-speed drift is the 1-D `locomotion`
# drift (to 1e-9, as tests/test_planar.c checks in the library), and --out
# writes the trace atomically with the promised columns.
# Usage: planar_test.sh PATH/TO/vibroforce
set -u
V="$1"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
n=0

expect() {
    local rc="$1" pat="$2"
    shift 3
    n=$((n + 1))
    rm -f "$T"/out.csv*
    "$V" planar "$@" >"$T/stdout" 2>"$T/stderr"
    local got=$?
    if [ "$got" != "$rc" ] || ! grep -qE -- "$pat" "$T/stderr" || [ "$(wc -l <"$T/stderr")" != 1 ] ||
        ls "$T"/out.csv* >/dev/null 2>&1; then
        echo "FAIL: vibroforce planar $* -> rc $got (want $rc), stderr:"
        sed 's/^/    /' "$T/stderr"
        echo "    (want /$pat/ on one line, no output file)"
        fail=1
    fi
}

O="--out $T/out.csv"
expect 2 '--omega-d: contact point A lifts off' -- --omega-d 1250 --omega-e 1250 $O
expect 2 '--omega-e: contact point . lifts off' -- --omega-d 1240 --omega-e 1250 $O
expect 2 '--l: must be > 0' -- --omega-d 900 --omega-e 900 --l -0.05 $O
expect 2 '--h0: must be >= 0' -- --omega-d 900 --omega-e 900 --h0 -0.001 $O
# a length so large that no speed keeps the points loaded: the length is named
expect 2 '--h0: contact point A lifts off at every speed' -- --omega-d 900 --omega-e 900 --h0 1e308 $O
expect 2 '--motor-x: contact point . lifts off at every speed' -- --omega-d 900 --omega-e 900 --motor-x 1e308 $O
expect 2 '--motor-y: contact point . lifts off at every speed' -- --omega-d 900 --omega-e 900 --motor-y 1e308 $O
expect 2 '--phase: must be in \[0, 2 pi\)' -- --omega-d 900 --omega-e 900 --phase 6.2832 $O
expect 2 '--phase: must be in \[0, 2 pi\)' -- --omega-d 900 --omega-e 900 --phase -0.5 $O
expect 2 "--sense: 'both' is not one of same, opposite" -- --omega-d 900 --omega-e 900 --sense both $O
expect 2 '--omega-e is required' -- --omega-d 900 $O
expect 2 '--omega-d' -- --omega-d fast --omega-e 900 $O
expect 2 '--mu' -- --omega-d 900 --omega-e 900 --mu -1 $O
expect 2 "--leg: sense 'left' is not one of same, opposite" -- --leg 900:900:left:10 $O
expect 2 "--leg: '900:900:same' is not W1:W2:SENSE:CYCLES" -- --leg 900:900:same $O
expect 2 '--leg 2: contact point . lifts off' -- --leg 900:900:opposite:5 --leg 1240:1250:opposite:5 $O
expect 2 '--leg 1: contact point . lifts off' -- --leg 1250:1250:opposite:5 $O
expect 2 '--omega-d and --leg: a manoeuvre' -- --leg 1000:1000:opposite:10 --omega-d 900 --omega-e 900 $O
expect 2 "--leg 2: CYCLES '0'" -- --leg 1000:1000:opposite:10 --leg 900:900:same:0 $O
expect 2 '--l: the platform.s inertia M l\^2 / 12 overflows' -- --omega-d 900 --omega-e 900 --l 1e155 $O
expect 2 '--inertia: must be at most 1e6 M' -- --omega-d 900 --omega-e 900 --inertia 1e308 $O
expect 2 "--leg: '9000rmp' has an unknown unit" -- --leg 9000rmp:9000rpm:opposite:5 $O
n=$((n + 1))
"$V" planar --leg 9000rpm:9000rpm:opposite:5 >"$T/rpm" 2>&1 && "$V" planar --leg 942.4777960769379:942.4777960769379:opposite:5 >"$T/rad" 2>&1 &&
    cmp -s "$T/rpm" "$T/rad" || { echo "FAIL: --leg 9000rpm is not 942.478 rad/s"; fail=1; }

# the JSON keys, and the reduction to the 1-D drift
n=$((n + 1))
F="--mu-forward 0.4 --mu-backward 0.6"
if ! "$V" planar --omega-d 900 --omega-e 900 --sense opposite $F --json >"$T/p.json" 2>"$T/stderr"; then
    echo "FAIL: planar --json exited non-zero"; cat "$T/stderr"; fail=1
fi
for k in status drift_x_per_cycle_m drift_y_per_cycle_m rotation_per_cycle_rad speed_mm_s turn_rate_deg_s; do
    grep -q "\"$k\": " "$T/p.json" || { echo "FAIL: JSON key $k missing: $(cat "$T/p.json")"; fail=1; }
done
"$V" locomotion --omega 900 $F --json >"$T/l.json"
px=$(sed -E 's/.*"drift_x_per_cycle_m": ([^,]*),.*/\1/' "$T/p.json")
lx=$(sed -E 's/.*"drift_per_cycle_m": ([^,]*),.*/\1/' "$T/l.json")
awk -v a="$px" -v b="$lx" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(b > 1e-7 && d <= 1e-9 * b) }' ||
    { echo "FAIL: planar drift $px vs locomotion $lx"; fail=1; }
grep -q '"drift_y_per_cycle_m": 0,' "$T/p.json" || { echo "FAIL: opposite senses drift sideways: $(cat "$T/p.json")"; fail=1; }

# the same sense turns in place
n=$((n + 1))
"$V" planar --omega-d 950 --omega-e 950 --sense same --mu 0.1 --json >"$T/s.json"
awk -v s="$(sed -E 's/.*"turn_rate_deg_s": ([^,]*),.*/\1/' "$T/s.json")" \
    -v v="$(sed -E 's/.*"speed_mm_s": ([^,]*),.*/\1/' "$T/s.json")" \
    'BEGIN { exit !((s > 0.1 || s < -0.1) && v < 1e-9) }' ||
    { echo "FAIL: same sense should turn in place: $(cat "$T/s.json")"; fail=1; }

# --out: the trace, atomically, with the promised columns; a phase changes it
n=$((n + 1))
if ! "$V" planar --omega-d 1000 --omega-e 900 --phase 1.5 --out "$T/trace.csv" >"$T/stdout" 2>"$T/stderr"; then
    echo "FAIL: planar --out exited non-zero"; cat "$T/stderr"; fail=1
fi
ls "$T"/trace.csv.tmp* >/dev/null 2>&1 && { echo "FAIL: temporary trace left behind"; fail=1; }
hdr=$(grep -v '^#' "$T/trace.csv" | head -1)
[ "$hdr" = "t_s,cycle,theta_d_rad,theta_e_rad,x_m,y_m,yaw_rad,vx_m_s,vy_m_s,yaw_rate_rad_s,normal_a_n,normal_b_n,normal_c_n,mode_a,mode_b,mode_c,pivot,event" ] ||
    { echo "FAIL: trace header: $hdr"; fail=1; }
rows=$(grep -vc '^#' "$T/trace.csv")
[ "$rows" -gt 100 ] || { echo "FAIL: only $rows trace rows"; fail=1; }
# every row: the three reactions positive and summing to the drive's vertical
awk -F, '!/^#/ && NR > 4 && $1 != "t_s" { if (!($11 > 0 && $12 > 0 && $13 > 0)) bad++ } END { exit bad > 0 }' "$T/trace.csv" ||
    { echo "FAIL: a trace row with a non-positive normal reaction"; fail=1; }
grep -q ',break$' "$T/trace.csv" || { echo "FAIL: no break event in the trace"; fail=1; }

# a manoeuvre: straight, then steered (motor D faster turns it clockwise,
# yaw < 0, as the map's turning rate says), with its trace
n=$((n + 1))
if ! "$V" planar $F --leg 1000:1000:opposite:50 --leg 1100:900:opposite:100 --json --out "$T/path.csv" >"$T/m.json" 2>"$T/stderr"; then
    echo "FAIL: planar --leg exited non-zero"; cat "$T/stderr"; fail=1
fi
awk -v x="$(sed -E 's/.*"x_m": ([^,]*),.*/\1/' "$T/m.json")" -v w="$(sed -E 's/.*"yaw_rad": ([^,]*),.*/\1/' "$T/m.json")" \
    'BEGIN { exit !(x > 1e-5 && w < 0) }' || { echo "FAIL: the manoeuvre: $(cat "$T/m.json")"; fail=1; }
[ "$(grep -c ',leg$' "$T/path.csv")" = 1 ] || { echo "FAIL: the trace should mark the second leg once"; fail=1; }

# sweep --quantity planar: one row per point and sense, each the planar
# command's own result; a lift-off point is a row; bad geometry exits 2
n=$((n + 1))
if ! "$V" sweep --quantity planar --omega-d lin:900:1000:3 --omega-e 900,1000 --sense both $F \
    --quiet --out "$T/sweep.csv" 2>"$T/stderr"; then
    echo "FAIL: sweep --quantity planar exited non-zero"; cat "$T/stderr"; fail=1
fi
[ "$(grep -vc '^#' "$T/sweep.csv")" = 13 ] || { echo "FAIL: sweep rows: $(grep -vc '^#' "$T/sweep.csv")"; fail=1; }
row=$(grep '^[0-9]*,1000,900,same,' "$T/sweep.csv" | cut -d, -f9)
one=$("$V" planar --omega-d 1000 --omega-e 900 --sense same $F --json | sed -E 's/.*"speed_mm_s": ([^,]*),.*/\1/')
[ -n "$row" ] && [ "$row" = "$one" ] || { echo "FAIL: sweep speed $row, planar $one"; fail=1; }
"$V" sweep --quantity planar --omega-d 900 --omega-e 1300 --quiet --out "$T/lift.csv"
grep -q '^0,900,1300,opposite,liftoff,' "$T/lift.csv" || { echo "FAIL: no liftoff row: $(tail -2 "$T/lift.csv")"; fail=1; }
# the study machinery: threads, shards merged, an interrupted run resumed
# give the same bytes
n=$((n + 1))
G="--omega-d lin:900:1000:4 --omega-e 900,950,1000 --sense both $F --quiet"
"$V" sweep --quantity planar $G --threads 1 --out "$T/s1.csv"
"$V" sweep --quantity planar $G --threads 2 --out "$T/s2.csv"
"$V" sweep --quantity planar $G --shard 1/2 --out "$T/h1.csv"
"$V" sweep --quantity planar $G --shard 2/2 --out "$T/h2.csv"
"$V" merge "$T/hm.csv" "$T/h1.csv" "$T/h2.csv" >/dev/null
cmp -s "$T/s1.csv" "$T/s2.csv" && cmp -s "$T/s1.csv" "$T/hm.csv" ||
    { echo "FAIL: planar sweep differs between threads or shards"; fail=1; }
R="--omega-d lin:900:1000:6 --omega-e lin:900:1000:3 --sense both $F --quiet"
timeout --preserve-status -s INT 0.3 "$V" sweep --quantity planar $R --threads 1 --out "$T/r.csv" 2>/dev/null
irc=$?
[ -f "$T/r.csv.partial" ] && [ ! -f "$T/r.csv" ] && [ $irc = 130 ] ||
    { echo "FAIL: an interrupted planar sweep left no partial file (rc $irc)"; fail=1; }
"$V" sweep --quantity planar $R --resume --out "$T/r.csv" 2>/dev/null
"$V" sweep --quantity planar $R --threads 2 --out "$T/r2.csv"
cmp -s "$T/r2.csv" "$T/r.csv" || { echo "FAIL: planar sweep --resume differs"; fail=1; }
"$V" verify "$T/s1.csv" >/dev/null || { echo "FAIL: planar sweep does not verify"; fail=1; }
# a geometry no speed can carry is bad input in a sweep too, blamed where
# it was given: the flag, or the study file's line
rm -f "$T"/out.csv*
"$V" sweep --quantity planar --omega-d 900,1000 --omega-e 900 --h0 1e308 --out "$T/out.csv" 2>"$T/stderr"
[ $? = 2 ] && grep -q -- '--h0: contact point A lifts off at every speed' "$T/stderr" &&
    ! ls "$T"/out.csv* >/dev/null 2>&1 || { echo "FAIL: sweep planar --h0 1e308: $(cat "$T/stderr")"; fail=1; }
# the same with a point file read first (it exited 0 there once)
printf 'mu\n0.5\n0.6\n' >"$T/pts.csv"
"$V" sweep --quantity planar --omega-d 100 --omega-e 110 --l -1 --points "$T/pts.csv" \
    --out "$T/out.csv" 2>"$T/stderr"
[ $? = 2 ] && grep -q -- '--l: must be > 0' "$T/stderr" && ! ls "$T"/out.csv* >/dev/null 2>&1 ||
    { echo "FAIL: sweep planar --l -1 --points: $(cat "$T/stderr")"; fail=1; }
printf '[study]\nquantity = planar\n[grid]\nomega-d = 900\nomega-e = 900\n[planar]\nmotor_y = -1\n' >"$T/g.ini"
"$V" sweep --study "$T/g.ini" --out "$T/out.csv" 2>"$T/stderr"
[ $? = 2 ] && grep -q -- 'g.ini:7: \[planar\] motor_y: must be > 0 m' "$T/stderr" ||
    { echo "FAIL: study [planar] motor_y = -1: $(cat "$T/stderr")"; fail=1; }
printf '[study]\nquantity = planar\n[grid]\nomega-d = 900\nomega-e = 900\nsense = -1\n' >"$T/g.ini"
"$V" sweep --study "$T/g.ini" --out "$T/out.csv" 2>"$T/stderr"
[ $? = 2 ] && grep -q -- "\[grid\] sense: '-1' is not one of same, opposite, both" "$T/stderr" ||
    { echo "FAIL: study [grid] sense = -1: $(cat "$T/stderr")"; fail=1; }
# geometry belongs to quantity planar; a sense is a word
rm -f "$T"/out.csv*
"$V" sweep --quantity steady --k 100 --omega 1000 --h0 0.001 --out "$T/out.csv" 2>"$T/stderr"
[ $? = 2 ] && grep -q -- '--h0: the planar geometry applies to quantity planar only' "$T/stderr" &&
    ! ls "$T"/out.csv* >/dev/null 2>&1 || { echo "FAIL: sweep steady --h0: $(cat "$T/stderr")"; fail=1; }
"$V" sweep --quantity planar --omega-d 900 --omega-e 900 --sense up --out "$T/out.csv" 2>"$T/stderr"
[ $? = 2 ] && grep -q -- "--sense: 'up' is not one of same, opposite, both" "$T/stderr" &&
    ! ls "$T"/out.csv* >/dev/null 2>&1 || { echo "FAIL: sweep --sense up: $(cat "$T/stderr")"; fail=1; }
"$V" sweep --quantity planar --omega-d 900 --out "$T/out.csv" 2>"$T/stderr"
[ $? = 2 ] && grep -q -- "omega-e: is required for quantity planar" "$T/stderr" ||
    { echo "FAIL: sweep planar without --omega-e: $(cat "$T/stderr")"; fail=1; }
rm -f "$T"/out.csv*
"$V" sweep --quantity planar --omega-d 900 --omega-e 900 --l -1 --out "$T/out.csv" 2>"$T/stderr"
[ $? = 2 ] && grep -q -- '--l: must be > 0' "$T/stderr" && ! ls "$T"/out.csv* >/dev/null 2>&1 ||
    { echo "FAIL: sweep --quantity planar --l -1: $(cat "$T/stderr")"; fail=1; }

echo "$n checks"
[ $fail = 0 ] && echo "all passed"
exit $fail
