#!/usr/bin/env bash
# extreme_test.sh - the catalogue of bad and extreme inputs of issue 12 as a
# table: every command, every row run under `timeout`, with its expected
# exit code and a fragment of its output, and the invariants of an ok
# checked on every ok it prints (JSON) or writes (sweep CSV rows):
#   steady, design: every number finite, 0 < F_min <= F_mean <= F_max
#   simulate:       finite, 0 <= min <= mean <= max, separations <= losses
#   kc, omega:      finite results; omega's mean force equals the target
#   flexure:        every length, modulus and stiffness finite and > 0
#   onset:          the onset finite and below lift-off
# The table grows with every finding. Usage: extreme_test.sh PATH/TO/vibroforce
set -u
V="$1"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
n=0
LIMIT=${VF_EXTREME_LIMIT:-20} # seconds per call; every search is bounded, a call takes < 5 s

bad() {
    echo "FAIL: vibroforce $1: $2"
    sed 's/^/    /' "$T/out" | head -c 2000
    fail=1
}

# one value of a one-line JSON object: jv KEY FILE (a number, null or "string")
jv() { grep -o "\"$1\": [^,}]*" "$2" | head -1 | sed 's/^[^:]*: //'; }

# awk programs that exit 0 when the condition holds; numbers as awk reads them
num_ok() { # every argument a finite number
    for v in "$@"; do
        [[ "$v" =~ ^-?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?$ ]] || return 1
    done
}

check_steady_fields() { # FILE: the certified state's fields of an ok
    local f="$1" keys="x1_m x2_m x3_m theta1_rad theta2_rad theta3_rad force_mean_n force_mean_eq30_n force_min_n force_max_n ripple residual_norm"
    local vals=() k
    for k in $keys; do vals+=("$(jv "$k" "$f")"); done
    num_ok "${vals[@]}" || { echo "non-finite field in an ok: ${vals[*]}"; return 1; }
    awk -v mn="$(jv force_min_n "$f")" -v me="$(jv force_mean_n "$f")" -v mx="$(jv force_max_n "$f")" \
        -v x1="$(jv x1_m "$f")" \
        'BEGIN { exit !(mn > 0 && mn <= me && me <= mx && x1 > 0) }' ||
        { echo "ok with F_min, F_mean, F_max, x1 out of order"; return 1; }
}

# the invariants of an ok printed by command $1 into file $2
check_ok_json() {
    local cmd="$1" f="$2"
    case "$cmd" in
    steady) check_steady_fields "$f" ;;
    design)
        [ "$(jv steady_status "$f")" = '"ok"' ] || { echo "design ok on a non-ok state"; return 1; }
        check_steady_fields "$f" &&
            num_ok "$(jv k_n_per_m "$f")" "$(jv k_c_n_per_m "$f")" "$(jv stress_pa "$f")" \
                "$(jv safety_factor "$f")" "$(jv deflection_m "$f")" ||
            { echo "design ok with a non-finite number"; return 1; }
        ;;
    kc)
        num_ok "$(jv k_c_n_per_m "$f")" "$(jv x1_at_k_c_m "$f")" "$(jv force_mean_at_k_c_n "$f")" ||
            { echo "kc ok with a non-finite number"; return 1; }
        awk -v k="$(jv k_c_n_per_m "$f")" 'BEGIN { exit !(k > 0) }' || { echo "k_c <= 0"; return 1; }
        ;;
    omega)
        num_ok "$(jv omega_rad_s "$f")" "$(jv force_mean_n "$f")" "$(jv ripple "$f")" "$(jv x1_m "$f")" ||
            { echo "omega ok with a non-finite number"; return 1; }
        awk -v F="$(jv force_mean_n "$f")" -v t="$(jv force_target_n "$f")" \
            'BEGIN { d = F / t - 1; exit !(d <= 1e-9 && d >= -1e-9) }' ||
            { echo "omega ok off its target"; return 1; }
        ;;
    simulate)
        local mn me mx
        mn=$(jv force_min_n "$f") me=$(jv force_mean_n "$f") mx=$(jv force_max_n "$f")
        num_ok "$mn" "$me" "$mx" "$(jv drift_per_cycle_m "$f")" "$(jv impacts_per_s "$f")" ||
            { echo "simulate ok with a non-finite number"; return 1; }
        awk -v mn="$mn" -v me="$me" -v mx="$mx" -v l="$(jv contact_losses "$f")" -v s="$(jv separations "$f")" \
            'BEGIN { t = 1e-12 * mx; exit !(0 <= mn && mn <= mx && me >= mn - t && me <= mx + t && s <= l) }' ||
            { echo "simulate ok out of order"; return 1; }
        ;;
    flexure)
        local vals=() k
        for k in k_n_per_m E_pa length_m thickness_m width_m; do vals+=("$(jv "$k" "$f")"); done
        num_ok "${vals[@]}" || { echo "flexure ok with a non-finite number: ${vals[*]}"; return 1; }
        awk -v a="${vals[0]}" -v b="${vals[1]}" -v c="${vals[2]}" -v d="${vals[3]}" -v e="${vals[4]}" \
            'BEGIN { exit !(a > 0 && b > 0 && c > 0 && d > 0 && e > 0) }' || { echo "flexure ok <= 0"; return 1; }
        ;;
    onset)
        num_ok "$(jv omega_onset_rad_s "$f")" "$(jv omega_liftoff_rad_s "$f")" ||
            { echo "onset ok with a non-finite onset"; return 1; }
        awk -v o="$(jv omega_onset_rad_s "$f")" -v l="$(jv omega_liftoff_rad_s "$f")" \
            'BEGIN { exit !(o > 0 && o < l) }' || { echo "onset not below lift-off"; return 1; }
        ;;
    esac
}

# every ok row of a sweep CSV, by its header's column names
check_ok_csv() {
    grep -v '^#' "$1" | awk -F, '
        function fin(v) { return v ~ /^-?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?$/ }
        NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
        $c["status"] != "ok" { next }
        ("force_min_n" in c) && !(fin($c["force_min_n"]) && fin($c["force_mean_n"]) && fin($c["force_max_n"]) &&
            $c["force_min_n"] > 0 && $c["force_min_n"] <= $c["force_mean_n"] + 0 &&
            $c["force_mean_n"] <= $c["force_max_n"] + 0) { print "row " $1 ": ok out of order"; bad = 1 }
        ("k_c_n_per_m" in c) && !(fin($c["k_c_n_per_m"]) && $c["k_c_n_per_m"] > 0) { print "row " $1 ": k_c"; bad = 1 }
        ("omega_onset_rad_s" in c) && !fin($c["omega_onset_rad_s"]) { print "row " $1 ": onset"; bad = 1 }
        ("omega_rad_s" in c) && ("force_target_n" in c) && !fin($c["omega_rad_s"]) { print "row " $1 ": omega"; bad = 1 }
        END { exit bad }'
}

# t RC PATTERN ARGS...: exit code RC within LIMIT seconds, PATTERN (ERE) in
# stdout or stderr, and the invariants on an ok JSON object
t() {
    local rc="$1" pat="$2"
    shift 2
    n=$((n + 1))
    timeout -k 5 "$LIMIT" "$V" "$@" >"$T/out" 2>&1
    local got=$?
    if [ "$got" = 124 ]; then
        bad "$*" "did not return within $LIMIT s"
        return
    fi
    if [ "$got" != "$rc" ]; then
        bad "$*" "exit $got, want $rc"
        return
    fi
    grep -qE -- "$pat" "$T/out" || { bad "$*" "no /$pat/ in the output"; return; }
    if grep -q '"status": "ok"' "$T/out"; then
        local why
        why=$(check_ok_json "$1" "$T/out") || bad "$*" "$why"
    fi
}

# s PATTERN ARGS...: a sweep into $T/sweep.csv, exit 0, within LIMIT, every
# ok row keeping its invariants, PATTERN (ERE) among the statuses
s() {
    local pat="$1"
    shift
    n=$((n + 1))
    rm -f "$T"/sweep.csv*
    timeout -k 5 "$LIMIT" "$V" sweep "$@" --out "$T/sweep.csv" --quiet >"$T/out" 2>&1
    local got=$?
    if [ "$got" != 0 ]; then
        bad "sweep $*" "exit $got$([ "$got" = 124 ] && echo " (timeout)")"
        return
    fi
    local why
    why=$(check_ok_csv "$T/sweep.csv") || { bad "sweep $*" "$why"; return; }
    grep -qE -- "$pat" "$T/sweep.csv" || bad "sweep $*" "no /$pat/ among the rows"
}

NOT_OK='"status": "[a-z_]+"'
LOST='"status": "precision_lost"'

# ---- steady: huge damping printed ok with F_min = -0.727 N; the others hung
t 0 '"status": "ok"' steady --k 150 --b 0 --omega 1050 --json
t 0 '"status": "ok"' steady --k 150 --b 1e-300 --omega 1050 --json
t 0 '"status": "ok"' steady --k 150 --b 0.01 --omega 1260.58 --json
for b in 1e12 1e16 1e18 1e30 1e40 1e150; do
    t 3 "$LOST" steady --k 150 --b "$b" --omega 1050 --json
done
for b in 1e5 3e7 1e8 3e9 1e50 1e200 1e300; do
    t 3 "$NOT_OK" steady --k 150 --b "$b" --omega 1050 --json
    t 3 "$NOT_OK" steady --k 2.5e6 --b "$b" --omega 1050 --json
done
t 3 '"status": "work_limit"' steady --k 1e17 --b 0.01 --omega 1050 --json
t 3 '"status": "work_limit"' steady --k 1e20 --b 0.01 --omega 1050 --json
for k in 1e-300 1e-6 1e12 1e300; do
    t 3 "$NOT_OK" steady --k "$k" --b 0.01 --omega 1050 --json
done
t 3 "$NOT_OK" steady --k 0.1314147362611757 --b 4406.2364277735714 --omega 1207.0847457627119 --json
t 3 '"status": "below_onset"' steady --k 150 --b 0.01 --omega 1e-300 --json
t 3 '"status": "below_onset"' steady --k 150 --b 0.01 --omega 1050 --mu 1e300 --json
t 3 '"status": "below_onset"' steady --k 150 --b 0.01 --omega 1050 --g 1e300 --json
t 2 'lift-off' steady --k 150 --b 0.01 --omega 1050 --M 1e-300 --json
t 2 'out of range' steady --k 1e999 --b 0.01 --omega 1050

# ---- kc, omega, design (no_permissible_k and detaches at huge b or k
# are what inverse.c says today without a proof; see issue 12 item 2)
t 0 '"status": "ok"' kc --omega 1050 --b 0 --json
t 0 '"status": "ok"' kc --omega 1260.58 --b 0.01 --json
for b in 1e8 1e12 1e50 1e300; do t 3 "$NOT_OK" kc --omega 1050 --b "$b" --json; done
t 0 '"status": "ok"' omega --k 150 --force 0.03 --b 0 --json
for k in 1e-6 1e12 1e20 1e300; do t 3 "$NOT_OK" omega --k "$k" --force 0.03 --b 0.01 --json; done
t 3 "$NOT_OK" omega --k 150 --force 0.03 --b 1e12 --json
t 3 '"status": "force_unreachable"' omega --k 150 --force 1e300 --b 0.01 --json
t 3 "$NOT_OK" omega --k 150 --force 1e-300 --b 0.01 --json
t 2 'beyond the range of doubles' design --force 0.03 --E 1e-300 --json
t 3 "$NOT_OK" design --force 0.03 --E 1e300 --json
t 3 "$NOT_OK" design --force 1e300 --json
t 0 '"status": "ok"' design --force 0.03 --b-range 1e-300:1e300 --json

# ---- simulate: --b 1e150 printed "force mean -nan", 1e200 "resonance"
for b in 1e8 1e12 1e50 1e150 1e200 1e300; do
    t 3 'precision_lost' simulate --b "$b" --json
done
t 3 'work_limit' simulate --k 1e17 --b 0.01 --omega 1050 --json
t 3 'precision_lost' simulate --k 1e-300 --b 0.01 --omega 1050 --json
t 3 'precision_lost' simulate --gap 1e300 --json
t 3 'precision_lost' simulate --target object --object-mass 1e-300 --json
t 0 '"status": "ok"' simulate --b 0 --json
t 0 '"status": "ok"' simulate --k 1e-6 --b 0.01 --omega 1050 --json
t 0 '"status": "ok"' simulate --k 1e12 --b 0.01 --omega 1050 --json
t 0 '"status": "ok"' simulate --k 150 --b 0.01 --omega 1e-300 --json
t 0 '"status": "ok"' simulate --k 150 --b 0.01 --omega 1260.58 --json
t 0 '"status": "ok"' simulate --target object --object-mass 1e300 --json
t 0 '"status": "ok"' simulate --target none --M 1e-300 --omega 1e-200 --json
t 0 '"separations": 0,' simulate --k 5000 --b 20 --omega 1100 --cycles 200 --json
t 0 'separations' simulate --k 5000 --b 20 --omega 1100 --cycles 200

# ---- flexure: E = 1e300, l = 1e-300 printed k = inf
t 2 'k = E B t\^3 / \(4 l\^3\) is beyond the range of doubles.*--E 1e\+300 --length 1e-300' \
    flexure --E 1e300 --length 1e-300 --thickness 1 --width 1
t 2 'beyond the range of doubles' flexure --E 1e-300 --length 1e300 --thickness 1 --width 1
t 2 'E = 4 k l\^3 / \(B t\^3\) is beyond' flexure --k 1e300 --length 1e300 --thickness 1e-300 --width 1
t 2 'length = cbrt' flexure --k 1e-300 --E 1e300 --thickness 1e300 --width 1e300
t 2 'thickness = cbrt' flexure --k 1e300 --E 1e-300 --length 1e300 --width 1e-300
t 2 'width = 4 k l\^3 / \(E t\^3\) is beyond' flexure --k 1e300 --E 1e-300 --length 1e300 --thickness 1
t 2 'tip stress' flexure --E 70e9 --length 0.015 --thickness 1e-4 --width 8e-3 --force-max 1e300
t 0 '"k_n_per_m": 2.5' flexure --E 1e300 --length 1e100 --thickness 1e100 --width 1 --json
t 0 '"status": "ok"' flexure --E 1e-10 --length 1e-110 --thickness 1e-110 --width 1 --json

# ---- onset
t 0 '"status": "ok"' onset --M 1e-300 --json
t 3 '"status": "no_locomotion"' onset --mu 1e300 --json
t 0 '"status": "ok"' onset --mu-forward 0.4 --mu-backward 0.6 --json

# ---- sweep: the k log:1e-300:1e300 study ran > 9 min; the big grid of
# issue 12 stopped for ever at row 186480, whose neighbours are these
s 'ok' --quantity steady --k log:1e-300:1e300:13 --b 0.01 --omega 1050
s 'precision_lost' --quantity steady --k 150 --b log:1e-300:1e300:13 --omega 1050
s 'detaches' --quantity steady --k log:0.1:1e6:60 --omega 1202.2288135593221,1207.0847457627119,1211.9406779661017 \
    --b 3120.2390161833577,4406.2364277735714,6222.2296866452395
s 'ok' --quantity kc --omega lin:974:1260:5 --b log:1e-300:1e300:7
s 'detaches' --quantity omega --force 0.03 --k log:1e-6:1e20:6 --b 0.01
s 'ok' --quantity onset --object-mass log:1e-300:1e300:7

# ---- merge: the two halves of an extreme sweep give the single run's bytes
n=$((n + 1))
A=(--quantity steady --k log:1e-300:1e300:13 --b 1e-300,0.01,1e12 --omega 1050 --quiet)
if timeout -k 5 "$LIMIT" "$V" sweep "${A[@]}" --out "$T/all.csv" &&
    timeout -k 5 "$LIMIT" "$V" sweep "${A[@]}" --shard 1/2 --out "$T/p1.csv" &&
    timeout -k 5 "$LIMIT" "$V" sweep "${A[@]}" --shard 2/2 --out "$T/p2.csv" &&
    timeout -k 5 "$LIMIT" "$V" merge "$T/m.csv" "$T/p1.csv" "$T/p2.csv" >/dev/null 2>&1; then
    cmp -s <(grep -v '^#' "$T/all.csv") <(grep -v '^#' "$T/m.csv") ||
        { echo "FAIL: merged halves differ from the single run"; fail=1; }
    why=$(check_ok_csv "$T/m.csv") || { echo "FAIL: merged sweep: $why"; fail=1; }
else
    echo "FAIL: sweep shards or merge of an extreme study"
    fail=1
fi

[ $fail = 0 ] && echo "extreme: $n checks passed"
exit $fail
