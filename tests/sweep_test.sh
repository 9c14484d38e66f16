#!/usr/bin/env bash
# sweep_test.sh - the study runner's promises: the same bytes for any
# number of threads, for 4 shards run by GNU parallel and merged, and after
# SIGINT / SIGTERM / SIGKILL and --resume; progress only on a terminal; bad
# grids, studies and merges refused without touching existing output.
# Usage: sweep_test.sh PATH/TO/vibroforce
set -u
V="$1"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
n=0
# check CONDITION MESSAGE; commands whose exit code matters store it in $rc first
check() { n=$((n + 1)); if ! eval "$1"; then echo "FAIL: $2"; fail=1; fi; }
GRID=(--quantity steady --k log:10:20000:40 --omega lin:980:1250:30 --b log:0.001:1:5)
G=("${GRID[@]}" --quiet)

"$V" sweep "${G[@]}" --threads 1 --out "$T/one.csv"; rc=$?
check '[ $rc = 0 ]' "single-thread sweep"
"$V" sweep "${G[@]}" --threads 2 --out "$T/two.csv"
"$V" sweep "${G[@]}" --threads 3 --out "$T/three.csv"
check 'cmp -s "$T/one.csv" "$T/two.csv" && cmp -s "$T/one.csv" "$T/three.csv"' "output depends on --threads"
check '[ "$(grep -vc "^#" "$T/one.csv")" = 6001 ]' "one row per point plus the column line"
check '! ls "$T"/*.partial >/dev/null 2>&1' "a finished sweep leaves no partial file"
check 'grep -q "^index,k_n_per_m,b_n_s_per_m,omega_rad_s,status,x1_m" "$T/one.csv"' "steady columns"
check 'grep -q "^# study_id: " "$T/one.csv"' "study id in the header"

# 4 shards through GNU parallel, merged in any order
parallel --will-cite "$V" sweep "${G[@]}" --threads 1 --shard {}/4 --out "$T/part{}.csv" ::: 1 2 3 4
"$V" merge "$T/merged.csv" "$T/part3.csv" "$T/part1.csv" "$T/part4.csv" "$T/part2.csv"; rc=$?
check '[ $rc = 0 ] && cmp -s "$T/one.csv" "$T/merged.csv"' "merge of 4 shards differs from the single run"
check 'grep -q "^# shard: 2/4" "$T/part2.csv"' "shard line"
echo keep >"$T/existing.csv"
"$V" merge "$T/existing.csv" "$T/part1.csv" "$T/part2.csv" "$T/part4.csv" 2>"$T/err"; rc=$?
check '[ $rc != 0 ] && grep -q "rows 3000..4479 are missing (between" "$T/err" && [ "$(cat "$T/existing.csv")" = keep ]' "merge with a gap"
"$V" merge "$T/existing.csv" "$T/part1.csv" "$T/part2.csv" "$T/part2.csv" "$T/part3.csv" "$T/part4.csv" 2>"$T/err"; rc=$?
check '[ $rc != 0 ] && grep -q "row 1480 is in more than one part" "$T/err" && [ "$(cat "$T/existing.csv")" = keep ]' "merge with an overlap"
"$V" sweep --quantity steady --k log:10:20000:40 --omega lin:980:1250:30 --b 0.01 --quiet --out "$T/other.csv"
"$V" merge "$T/existing.csv" "$T/part1.csv" "$T/other.csv" 2>"$T/err"; rc=$?
check '[ $rc != 0 ] && grep -q "come from different studies" "$T/err" && [ "$(cat "$T/existing.csv")" = keep ]' "merge of different studies"

# interruption: the grid grows until the signal arrives mid-run
interrupt() { # SIGNAL NAME -> sets $got, $grid
    local sig=$1 nb=$2
    for scale in 40 160 640; do
        grid=(--quantity steady --k log:10:20000:100 --omega lin:980:1250:$scale --b log:0.001:1:$nb --quiet)
        rm -f "$T/$3.csv" "$T/$3.csv.partial"
        "$V" sweep "${grid[@]}" --threads 2 --out "$T/$3.csv" &
        local pid=$!
        sleep 0.3
        kill -"$sig" $pid 2>/dev/null
        wait $pid 2>/dev/null
        got=$?
        [ $got != 0 ] && return
    done
}
interrupt INT 10 int
check '[ $got = 130 ] && [ -f "$T/int.csv.partial" ] && [ ! -f "$T/int.csv" ]' "SIGINT: exit 130, partial file, no final file (got $got)"
"$V" sweep "${grid[@]}" --threads 2 --out "$T/int.csv" 2>"$T/err"; rc=$?
check '[ $rc = 2 ] && grep -q "use --resume\|continue it with --resume" "$T/err"' "an existing partial file without --resume"
"$V" sweep "${grid[@]}" --threads 1 --out "$T/int.csv" --resume
"$V" sweep "${grid[@]}" --threads 2 --out "$T/int_full.csv"
check 'cmp -s "$T/int.csv" "$T/int_full.csv"' "SIGINT + --resume differs from an uninterrupted run"
interrupt TERM 10 term
check '[ $got = 143 ] && [ -f "$T/term.csv.partial" ]' "SIGTERM: exit 143 and a partial file (got $got)"
"$V" sweep "${grid[@]}" --threads 2 --out "$T/term.csv" --resume
# its own grid's uninterrupted run (the grid grows until the signal lands)
"$V" sweep "${grid[@]}" --threads 2 --out "$T/term_full.csv"
check 'cmp -s "$T/term.csv" "$T/term_full.csv"' "SIGTERM + --resume differs from an uninterrupted run"
interrupt KILL 10 kill
check '[ -f "$T/kill.csv.partial" ]' "SIGKILL leaves the partial file"
"$V" sweep "${grid[@]}" --threads 2 --out "$T/kill.csv" --resume
check 'cmp -s "$T/kill.csv" "$T/int_full.csv"' "SIGKILL + --resume differs from an uninterrupted run"
grid10=("${grid[@]}")
interrupt INT 11 diff
mv "$T/diff.csv.partial" "$T/int.csv.partial"
"$V" sweep "${grid10[@]}" --threads 2 --out "$T/int.csv" --resume 2>"$T/err"; rc=$?
check '[ $rc = 2 ] && grep -q "not a partial run of this study" "$T/err"' "resuming another study's partial file"

# progress: on a terminal only
# (a grid that takes over a second, so that progress is due)
BIG=(--quantity steady --k log:10:20000:100 --omega lin:980:1250:200 --b log:0.001:1:8)
script -qec "$V sweep ${BIG[*]} --threads 2 --out $T/tty.csv" /dev/null >"$T/tty.out" 2>&1
check 'grep -q "points/s" "$T/tty.out"' "progress on a terminal"
"$V" sweep "${BIG[@]}" --threads 2 --out "$T/notty.csv" 2>"$T/err"
check '[ ! -s "$T/err" ]' "no progress when stderr is not a terminal"

# bad input: exit 2, one line naming the problem, existing output untouched
bad() { # PATTERN -- ARGS...
    local pat="$1"
    shift 2
    n=$((n + 1))
    echo keep >"$T/existing.csv"
    "$V" sweep "$@" 2>"$T/err" >/dev/null
    local rc=$?
    if [ $rc != 2 ] || ! grep -qE -- "$pat" "$T/err" || [ "$(wc -l <"$T/err")" != 1 ] ||
        [ "$(cat "$T/existing.csv")" != keep ] || ls "$T"/existing.csv.* >/dev/null 2>&1; then
        echo "FAIL: sweep $* -> rc $rc"; sed 's/^/    /' "$T/err"; fail=1
    fi
}
O=(--out "$T/existing.csv" --quiet)
bad "--k: 'lin:1:2' is not lin:START:STOP:N" -- --quantity steady --k lin:1:2 "${O[@]}"
bad "--k: 'log:-1:10:5': a log grid needs START > 0" -- --quantity steady --k log:-1:10:5 "${O[@]}"
bad "--b: 'lin:0:1:0': N must be between 1 and" -- --quantity steady --b lin:0:1:0 "${O[@]}"
bad "the grid has 1000000000000 points, more than the limit" -- --quantity steady --k log:1:10:10000 --omega lin:1000:1200:10000 --b log:0.01:1:10000 "${O[@]}"
bad "--quantity: 'force' is not one of steady, kc, omega, onset, design, locomotion" -- --quantity force "${O[@]}"
bad "--k: is not an axis of quantity 'kc'" -- --quantity kc --k 150 "${O[@]}"
bad "--mu-kinetic: 'lin:[0-9.]*:[0-9.]*:4': mu-kinetic-forward must not exceed mu-static-forward" -- --quantity steady --k 150 --b 0.01 --omega 1050 --mu-static 0.5 --mu-kinetic lin:0.3:0.6:4 "${O[@]}"
bad "--mu-static: sets mu-static-forward, as --mu-forward does" -- --quantity steady --k 150 --b 0.01 --omega 1050 --mu-forward 0.3,0.4 --mu-static 0.5 "${O[@]}"
bad "--object-mu: is not an axis of quantity 'steady'" -- --quantity steady --k 150 --b 0.01 --omega 1050 --object-mu 0.3,0.4 "${O[@]}"
bad "--M: '-1,2': must be > 0 kg" -- --quantity kc --b 0.01 --omega 1050 --M -1,2 "${O[@]}"
bad "--k: 'lin:-5:100:3': must be > 0" -- --quantity steady --k lin:-5:100:3 "${O[@]}"
bad "--force: is required for quantity 'omega'" -- --quantity omega --k 150 "${O[@]}"
bad "missing required flag --out" -- --quantity steady --quiet
printf '[study]\nquantity = steady\n[grid]\nk = 150\nstiffness = 3\n' >"$T/study.ini"
bad "study.ini:5: unknown key 'stiffness' in section \[grid\]" -- --study "$T/study.ini" "${O[@]}"
printf '[study]\nquantity = steady\n[grid]\nk = lin:1:2\n' >"$T/study2.ini"
bad "study2.ini:4: \[grid\] k: 'lin:1:2' is not lin:START:STOP:N" -- --study "$T/study2.ini" "${O[@]}"
bad "--shard: '5/4' is not I/N" -- --quantity steady --shard 5/4 "${O[@]}"

# an output that cannot be created is an I/O failure: exit 1
"$V" sweep --quantity steady --k 150 --omega 1050 --b 0.01 --out "$T/no/such/dir/x.csv" 2>"$T/err"; rc=$?
check '[ $rc = 1 ] && grep -q "cannot create .$T/no/such/dir/x.csv.partial." "$T/err"' "sweep into a missing folder (rc $rc)"

# every study file of the repository is valid and runs its quantity
for s in "$(dirname "$0")"/../studies/*.ini; do
    grep -q '^\[study\]' "$s" || continue
    n=$((n + 1))
    "$V" sweep --study "$s" --out "$T/study.csv" --quiet --threads 2 || { echo "FAIL: $s"; fail=1; }
done

# a grid past lift-off: rows with status liftoff, not a refused study
"$V" sweep --quantity steady --k 150 --b 0.01 --omega lin:1000:1300:5 --quiet --out "$T/lift.csv"; rc=$?
check '[ $rc = 0 ] && [ "$(grep -c ",1300,liftoff,nan," "$T/lift.csv")" = 1 ] && [ "$(grep -c ",ok," "$T/lift.csv")" = 4 ]' "lift-off rows"
# any model parameter is an axis, with its own column
"$V" sweep --quantity kc --omega 1050 --b 0.01 --mu-forward 0.4,0.5 --mu-backward lin:0.5:0.6:2 --quiet --out "$T/mu.csv"; rc=$?
check '[ $rc = 0 ] && grep -q "^index,omega_rad_s,b_n_s_per_m,mu_forward,mu_backward,status,k_c_n_per_m" "$T/mu.csv" && [ "$(grep -vc "^#" "$T/mu.csv")" = 5 ]' "friction axes of kc"
"$V" sweep --quantity locomotion --omega lin:800:1200:3 --mu-forward 0.4 --mu-backward 0.6 --quiet --out "$T/loc.csv"; rc=$?
check '[ $rc = 0 ] && grep -q "^0,800,ok,.*,forward,stick-fwd," "$T/loc.csv"' "locomotion sweep"
[ $fail = 0 ] && echo "sweep: $n checks passed"
exit $fail
