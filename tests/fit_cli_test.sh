#!/usr/bin/env bash
# fit_cli_test.sh - `vibroforce fit` from the command line (issue 9): every bad
# input exits 2 with one line naming the file, line and column (or the flag)
# and writes no output file; a good fit writes a params file that the other
# commands accept, the figure, and JSON with the promised keys; a force log
# made by `vibroforce simulate` goes through --trace.
# Usage: fit_cli_test.sh PATH/TO/vibroforce
set -u
V="$1"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
n=0

# the truth of the synthetic runs: direction-dependent friction, r 8 % high
TRUTH=(--mu-forward 0.42 --mu-backward 0.47 --r 0.0019116)
jnum() { grep -o "\"$1\": [^,}]*" | head -1 | sed 's/.*: //'; }

# expect RC PATTERN -- ARGS...: exit RC, one stderr line matching PATTERN, and
# neither the --out file nor the --plot folder nor a temporary file left
expect() {
    local rc="$1" pat="$2"
    shift 3
    n=$((n + 1))
    rm -rf "$T"/out.ini* "$T"/plot
    "$V" "$@" --out "$T/out.ini" --plot "$T/plot" >"$T/stdout" 2>"$T/stderr"
    local got=$?
    local lines
    lines=$(wc -l <"$T/stderr")
    if [ "$got" != "$rc" ] || ! grep -qE -- "$pat" "$T/stderr" || [ "$lines" != 1 ] ||
        ls "$T"/out.ini* >/dev/null 2>&1 || [ -e "$T/plot" ]; then
        echo "FAIL: vibroforce $* -> rc $got (want $rc), stderr:"
        sed 's/^/    /' "$T/stderr"
        echo "    (want /$pat/ on one line, no output file)"
        fail=1
    fi
}

# a run table from the certified steady solver at the truth (the CLI test
# checks the plumbing; tests/test_fit.c checks the fit on simulator data)
H=omega_rad_s,k_n_per_m,b_n_s_per_m,force_mean_n,force_min_n,force_max_n,force_mean_sd_n,force_min_sd_n,force_max_sd_n
echo "$H" >"$T/runs.csv"
for k in 150 600; do
    for w in 1000 1075 1150; do
        j=$("$V" steady --k $k --b 0.01 --omega $w "${TRUTH[@]}" --json)
        m=$(echo "$j" | jnum force_mean_n)
        a=$(echo "$j" | jnum force_min_n)
        b=$(echo "$j" | jnum force_max_n)
        awk -v k=$k -v w=$w -v m="$m" -v a="$a" -v b="$b" 'BEGIN {
            printf "%s,%s,0.01,%.10g,%.10g,%.10g,%.4g,%.4g,%.4g\n", w, k, m, a, b, 0.01*m, 0.01*a, 0.01*b }' >>"$T/runs.csv"
    done
done
FIT=(fit --fit mu-forward,mu-backward,r)

# ---- bad input: exit 2, one line naming the place, no file -----------------
sed 's/omega_rad_s,//; s/^[0-9]*,//' "$T/runs.csv" >"$T/nomega.csv"
expect 2 "nomega.csv:1: missing column omega_rad_s" -- "${FIT[@]}" --data "$T/nomega.csv"
sed '1s/force_mean_n/force_mean_mN/' "$T/runs.csv" >"$T/unit.csv"
expect 2 "unit.csv:1: column 4: unknown column 'force_mean_mN'" -- "${FIT[@]}" --data "$T/unit.csv"
sed '1s/$/,temperature_k/; 2,$s/$/,300/' "$T/runs.csv" >"$T/extra.csv"
expect 2 "extra.csv:1: column 10: unknown column 'temperature_k'" -- "${FIT[@]}" --data "$T/extra.csv"
awk -F, -v OFS=, 'NR == 3 { $4 = "0.07x" } { print }' "$T/runs.csv" >"$T/nan.csv"
expect 2 "nan.csv:3: column 4 \(force_mean_n\): '0.07x' is not a number" -- "${FIT[@]}" --data "$T/nan.csv"
awk -F, -v OFS=, 'NR == 4 { $8 = "-0.0005" } { print }' "$T/runs.csv" >"$T/negsd.csv"
expect 2 "negsd.csv:4: column 8 \(force_min_sd_n\): an sd must be > 0" -- "${FIT[@]}" --data "$T/negsd.csv"
awk -F, -v OFS=, 'NR == 5 { $9 = "" } { print }' "$T/runs.csv" >"$T/mixsd.csv"
expect 2 "sd for every measured value or for none.*mixsd.csv:5" -- "${FIT[@]}" --data "$T/mixsd.csv"
awk -F, -v OFS=, 'NR == 6 { $5 = "0.00001" } { print }' "$T/runs.csv" >"$T/detached.csv"
expect 2 "detached.csv:6: the measured minimum force 1e-05 N is indistinguishable from 0.*refused" -- "${FIT[@]}" --data "$T/detached.csv"
# min above max by far more than the noise: not one push's forces
awk -F, -v OFS=, 'NR == 7 { $5 = 1.2 * $6 } { print }' "$T/runs.csv" >"$T/order.csv"
expect 2 "order.csv:7: force_min_n .* N is above force_mean_n .* by more than 3 combined sd" -- "${FIT[@]}" --data "$T/order.csv"
# a simulate trace says its speed: cut at another it is refused
"$V" simulate --k 150 --b 0.01 --omega 1050 --cycles 100 --samples-per-cycle 16 --out "$T/sim.csv" >/dev/null
expect 2 "sim.csv: its header says omega_rad_s=1050, not --omega 1100" -- fit --fit mu --trace "$T/sim.csv" --omega 1100 --k 150 --b 0.01
# and the manipulator it was made with: taken from the header, refused if another is given
expect 2 "sim.csv: its header says k_n_per_m=150, not --k 5000" -- fit --fit mu --trace "$T/sim.csv" --omega 1050 --k 5000
# a run above lift-off, with nothing fitted that moves lift-off: bad input
awk -F, -v OFS=, 'NR == 4 { $1 = 1300 } { print }' "$T/runs.csv" >"$T/lift.csv"
expect 2 "lift.csv:4: omega_rad_s 1300 is at or above lift-off" -- fit --fit mu-forward,mu-backward --data "$T/lift.csv"
awk -F, -v OFS=, 'NR == 3 { NF = 5 } { print }' "$T/runs.csv" >"$T/short.csv"
expect 2 "short.csv:3: 5 cells, the header has 9" -- "${FIT[@]}" --data "$T/short.csv"
head -3 "$T/runs.csv" >"$T/two.csv"
expect 2 "2 runs for 3 fitted parameters" -- "${FIT[@]}" --data "$T/two.csv"
# a missing input is an I/O failure (exit 1), as everywhere; a device is bad input
expect 1 "cannot open run table '$T/none.csv'" -- "${FIT[@]}" --data "$T/none.csv"
expect 2 "run table '/dev/zero' is a character device" -- "${FIT[@]}" --data /dev/zero
expect 2 "r: lower bound 0.002 is above upper bound 0.001" -- fit --fit mu-forward,r:0.002:0.001 --data "$T/runs.csv"
expect 2 "'stiffness' is not a model parameter" -- fit --fit mu,stiffness --data "$T/runs.csv"
expect 2 "'omega' cannot be fitted: the speed is given per run" -- fit --fit omega --data "$T/runs.csv"
expect 2 "r: the start value 0.00177 is outside the bounds \[0.0018, 0.002\]" -- fit --fit mu,r:0.0018:0.002 --data "$T/runs.csv"
expect 2 "mu and mu-forward both fit mu-static-forward" -- fit --fit mu,mu-forward --data "$T/runs.csv"
expect 2 "fit: --fit NAME,... is required" -- fit --data "$T/runs.csv"
expect 2 "fit: no runs" -- fit --fit mu
expect 2 "--omega gives a trace's motor speed" -- "${FIT[@]}" --data "$T/runs.csv" --omega 1000
expect 2 "--fit: 'r:0.001': bounds are NAME:LO:HI" -- fit --fit r:0.001 --data "$T/runs.csv"

# ---- a force log through --trace -------------------------------------------
"$V" simulate --k 150 --b 0.01 --omega 1050 "${TRUTH[@]}" --cycles 1500 --samples-per-cycle 40 \
    --out "$T/sim.csv" >/dev/null
grep -v '^#' "$T/sim.csv" | awk -F, 'NR == 1 { print "t_s,force_n"; next }
    $1 > last { srand(NR); printf "%.12g,%.10g\n", $1, $8 + 2e-4 * (rand() + rand() + rand() - 1.5); last = $1 }' >"$T/log.csv"
awk -F, -v OFS=, 'NR == 200 { $1 = 0.001 } { print }' "$T/log.csv" >"$T/backwards.csv"
expect 2 "backwards.csv:200: column 1 \(t_s\): 0.001 is not after .* time must increase" -- fit --fit mu-backward --trace "$T/backwards.csv" --omega 1050
sed '1s/force_n/force_mN/' "$T/log.csv" >"$T/logunit.csv"
expect 2 "logunit.csv:1: column 2: unknown column 'force_mN'" -- fit --fit mu-backward --trace "$T/logunit.csv" --omega 1050
expect 2 "--trace .*log.csv: missing --omega" -- fit --fit mu-backward --trace "$T/log.csv"
head -50 "$T/log.csv" >"$T/shortlog.csv"
expect 2 "shortlog.csv: 1 whole actuation cycle in the trace: at least 20 are needed" -- fit --fit mu-backward --trace "$T/shortlog.csv" --omega 1050

n=$((n + 1))
rm -rf "$T/out.ini" "$T/plot"
if ! "$V" fit --fit mu-backward --trace "$T/log.csv" --omega 1050 --k 150 --b 0.01 --mu-forward 0.42 \
    --r 0.0019116 --json >"$T/trace.json" 2>"$T/stderr"; then
    echo "FAIL: the trace fit exited non-zero:"
    sed 's/^/    /' "$T/stderr"
    fail=1
else
    mb=$(jnum mu-backward <"$T/trace.json")
    used=$(jnum cycles_used <"$T/trace.json")
    # noise-free up to the sensor's 0.1 mN: mu_backward back to 1e-3
    if ! awk -v m="$mb" -v u="$used" 'BEGIN { exit !(m > 0.469 && m < 0.471 && u > 700 && u < 1500) }'; then
        echo "FAIL: the trace fit gave mu-backward $mb from $used cycles (want 0.47 +- 0.001, 700-1500 cycles)"
        fail=1
    fi
fi

# ---- a good fit: the params file, the figure, JSON ---------------------------
n=$((n + 1))
rm -rf "$T/out.ini" "$T/plot"
if ! "$V" "${FIT[@]}" --data "$T/runs.csv" --out "$T/out.ini" --plot "$T/plot" >"$T/stdout" 2>"$T/stderr"; then
    echo "FAIL: the good fit exited non-zero:"
    sed 's/^/    /' "$T/stderr"
    fail=1
fi
for f in out.ini plot/fit_runs.csv plot/fit_measured_vs_predicted.png plot/fit_measured_vs_predicted.svg; do
    n=$((n + 1))
    if [ ! -s "$T/$f" ]; then
        echo "FAIL: the good fit wrote no $f"
        fail=1
    fi
done
if ls "$T"/out.ini.tmp* "$T"/plot/*.tmp* >/dev/null 2>&1; then
    echo "FAIL: temporary files left behind"
    fail=1
fi
for cmd in "steady --k 150 --b 0.01 --omega 1100" "kc --b 0.01 --omega 1100" "omega --force 0.06 --k 150 --b 0.01"; do
    n=$((n + 1))
    # shellcheck disable=SC2086
    if ! "$V" $cmd --params "$T/out.ini" >/dev/null 2>"$T/stderr"; then
        echo "FAIL: vibroforce $cmd --params out.ini:"
        sed 's/^/    /' "$T/stderr"
        fail=1
    fi
done
n=$((n + 1))
r=$(grep '^r = ' "$T/out.ini" | sed 's/r = //')
if ! awk -v r="$r" 'BEGIN { exit !(r > 0.00191 && r < 0.001913) }'; then
    echo "FAIL: out.ini has r = $r (want the truth 0.0019116)"
    fail=1
fi
"$V" "${FIT[@]}" --data "$T/runs.csv" --json >"$T/fit.json"
for key in status parameters standard_errors correlation chi2 dof runs iterations measured predicted residual; do
    n=$((n + 1))
    if ! grep -q "\"$key\": " "$T/fit.json"; then
        echo "FAIL: the JSON has no key $key"
        fail=1
    fi
done

# ---- unidentifiable: exit 3, named, no params file ----------------------------
n=$((n + 1))
rm -f "$T/out.ini"
"$V" fit --fit m,r --data "$T/runs.csv" --out "$T/out.ini" --json >"$T/mr.json" 2>"$T/stderr"
rc=$?
if [ "$rc" != 3 ] || ! grep -q '"status": "unidentifiable"' "$T/mr.json" ||
    ! grep -q '"unidentifiable": \["m", "r"\]' "$T/mr.json" || [ -e "$T/out.ini" ]; then
    echo "FAIL: fit --fit m,r: rc $rc, $(head -c 300 "$T/mr.json")"
    fail=1
fi

# an --out that cannot be written is refused before the fit
n=$((n + 1))
"$V" "${FIT[@]}" --data "$T/runs.csv" --out "$T" >"$T/stdout" 2>"$T/stderr"; rc=$?
[ $rc = 2 ] && grep -q "fit: --out: '$T' is a folder" "$T/stderr" && [ ! -s "$T/stdout" ] ||
    { echo "FAIL: fit --out FOLDER (rc $rc)"; cat "$T/stderr"; fail=1; }
echo "$n checks"
exit $fail
