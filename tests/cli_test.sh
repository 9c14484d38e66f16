#!/usr/bin/env bash
# cli_test.sh - the command-line contract: every bad input exits non-zero
# with one line naming what is wrong and where, and creates no output file;
# good runs write what they promise. Usage: cli_test.sh PATH/TO/vibroforce
set -u
V="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
n=0

# expect RC PATTERN -- ARGS...: exit code RC, stderr matching PATTERN,
# exactly one line on stderr, and no $T/out.csv left behind
expect() {
    local rc="$1" pat="$2"
    shift 3
    n=$((n + 1))
    rm -f "$T"/out.csv*
    "$V" "$@" >"$T/stdout" 2>"$T/stderr"
    local got=$?
    local lines
    lines=$(wc -l <"$T/stderr")
    if [ "$got" != "$rc" ] || ! grep -qE -- "$pat" "$T/stderr" || [ "$lines" != 1 ] ||
        ls "$T"/out.csv* >/dev/null 2>&1; then
        echo "FAIL: vibroforce $* -> rc $got (want $rc), stderr:"
        sed 's/^/    /' "$T/stderr"
        echo "    (want /$pat/ on one line, no output file)"
        fail=1
    fi
}

# expect_ok ARGS...: exit 0
expect_ok() {
    n=$((n + 1))
    if ! "$V" "$@" >"$T/stdout" 2>"$T/stderr"; then
        echo "FAIL: vibroforce $* exited $?:"
        sed 's/^/    /' "$T/stderr"
        fail=1
    fi
}

printf '[platform]\nM = 0.12\nmu = abc\n' >"$T/abc.ini"
printf '[platform]\nM = 0.12\nmu = 1e999\n' >"$T/huge.ini"
printf '[platform]\nM = 0.12\nfoo = 3\n' >"$T/key.ini"
printf '[platform]\nM = 0.12\n[motors]\nspeed = 3\n' >"$T/section.ini"
printf '[platform]\nM = 0.12\n[motors]\n' >"$T/emptysection.ini"
printf '[platform]\nM = 0.12\nthis is not a key value line\n' >"$T/junk.ini"
printf '[platform]\nM = -0.12\n' >"$T/negmass.ini"
printf '[platform]\nmu = nan\n' >"$T/nanmu.ini"
printf '[manipulator]\nb = -1\n' >"$T/negb.ini"
printf '[platform]\nomega = 1300\n' >"$T/lift.ini"
printf '[platform]\nM = 0.12\nM = 0.13\n' >"$T/dup.ini"
printf '[manipulator]\nk = 150\nb = 0.01\n[platform]\nomega = 1050\n' >"$T/good.ini"

O=(--out "$T/out.csv" --cycles 20)
expect 1 "cannot open params file '$T/nope.ini': No such file" -- simulate --params "$T/nope.ini" "${O[@]}"
expect 2 "abc.ini:3: .*mu.*'abc' is not a number" -- simulate --params "$T/abc.ini" "${O[@]}"
expect 2 "huge.ini:3: .*mu.*out of range" -- simulate --params "$T/huge.ini" "${O[@]}"
expect 2 "key.ini:3: unknown key 'foo' in section \[platform\]" -- simulate --params "$T/key.ini" "${O[@]}"
expect 2 "section.ini:3: unknown section \[motors\]" -- simulate --params "$T/section.ini" "${O[@]}"
expect 2 "emptysection.ini:3: unknown section \[motors\]" -- simulate --params "$T/emptysection.ini" "${O[@]}"
expect 2 "junk.ini:3: expected 'key = value'" -- simulate --params "$T/junk.ini" "${O[@]}"
expect 2 "dup.ini:3: key 'M' given twice" -- simulate --params "$T/dup.ini" "${O[@]}"
expect 2 "negmass.ini:2: \[platform\] M: must be > 0 kg" -- simulate --params "$T/negmass.ini" "${O[@]}"
expect 2 "nanmu.ini:2: .*mu.*not a finite number" -- simulate --params "$T/nanmu.ini" "${O[@]}"
expect 2 "negb.ini:2: \[manipulator\] b: must be >= 0" -- simulate --params "$T/negb.ini" "${O[@]}"
expect 2 "lift.ini:2: \[platform\] omega: .*lift-off \(omega_liftoff = 1260.58" -- simulate --params "$T/lift.ini" "${O[@]}"
expect 2 "^vibroforce: --mu: 'abc' is not a number" -- simulate --mu abc "${O[@]}"
expect 2 "^vibroforce: --mu: '1e999' is out of range" -- simulate --mu 1e999 "${O[@]}"
expect 2 "^vibroforce: --M: must be > 0 kg, got -0.1" -- simulate --M -0.1 "${O[@]}"
expect 2 "^vibroforce: --m: must be > 0 kg" -- simulate --m 0 "${O[@]}"
expect 2 "^vibroforce: --object-mass: must be >= 0 kg" -- simulate --object-mass -1 "${O[@]}"
expect 2 "^vibroforce: --mu: 'NaN' is not a finite number" -- simulate --mu NaN "${O[@]}"
expect 2 "^vibroforce: --b: must be >= 0 N s/m, got -1" -- simulate --b -1 "${O[@]}"
expect 2 "^vibroforce: --omega: 1300 rad/s is at or above lift-off \(omega_liftoff = 1260.58" -- simulate --omega 1300 "${O[@]}"
expect 2 "lift-off" -- locomotion --omega 1300 --json
# a command lists and accepts only the flags it uses: onset has no speed
expect 2 "^vibroforce: onset: unknown option '--omega' \(see 'vibroforce onset --help'\)" -- onset --omega 1300 --json
expect 2 "unknown option '--bogus'" -- simulate --bogus "${O[@]}"
expect 2 "option '--k' needs a value" -- simulate "${O[@]}" --k
expect 2 "--target: 'floor' is not one of wall, object, none" -- simulate --target floor "${O[@]}"
expect 2 "--gap: must be >= 0 m" -- simulate --gap -1e-3 "${O[@]}"
expect 2 "--cycles: '0' is outside" -- simulate --cycles 0 --out "$T/out.csv"
expect 1 "cannot create '$T/missing/dir/x.csv'" -- simulate --k 150 --b 0.01 --omega 1050 --cycles 5 --tail-cycles 5 --out "$T/missing/dir/x.csv"
expect 2 "unknown command 'simulat'" -- simulat
expect 2 "unexpected argument 'extra'" -- onset extra

# onset --omega at lift-off is checked only where omega matters: here not
rm -f "$T/out.csv"
expect_ok onset --mu 0.3 --json
grep -q '"omega_onset_rad_s": 822.7' "$T/stdout" || { echo "FAIL: onset --mu 0.3"; cat "$T/stdout"; fail=1; }
for key in omega_c_min_rad_s omega_onset_rad_s omega_liftoff_rad_s; do
    grep -q "\"$key\": " "$T/stdout" || { echo "FAIL: onset --json lacks $key"; fail=1; }
done

# a trace is written only with --out, atomically, with the promised columns
expect_ok simulate --params "$T/good.ini" --cycles 30 --samples-per-cycle 8 --out "$T/trace.csv"
header=$(grep -v '^#' "$T/trace.csv" | head -1)
want="t_s,theta_rad,x_platform_m,v_platform_m_s,x_object_m,v_object_m_s,deformation_m,force_n,platform_mode,object_mode,contact"
[ "$header" = "$want" ] || { echo "FAIL: trace header '$header'"; fail=1; }
rows=$(grep -vc '^#' "$T/trace.csv")
[ "$rows" -gt 240 ] || { echo "FAIL: trace has $rows lines"; fail=1; }
ls "$T"/trace.csv.tmp* >/dev/null 2>&1 && { echo "FAIL: temporary trace left behind"; fail=1; }
before=$(ls "$T" | wc -l)
expect_ok simulate --params "$T/good.ini" --cycles 30
[ "$(ls "$T" | wc -l)" = "$before" ] || { echo "FAIL: simulate without --out wrote a file"; fail=1; }
expect_ok simulate --params "$T/good.ini" --cycles 30 --json
for key in force_mean_n force_min_n force_max_n contact_losses cycles events; do
    grep -q "\"$key\": " "$T/stdout" || { echo "FAIL: simulate --json lacks $key"; fail=1; }
done

# steady, kc, omega, flexure
expect_ok steady --k 150 --b 0.01 --omega 1050 --json
for key in status x1_m x2_m x3_m theta1_rad theta2_rad theta3_rad force_mean_n force_mean_eq30_n \
    force_min_n force_max_n ripple residual_norm iterations; do
    grep -q "\"$key\": " "$T/stdout" || { echo "FAIL: steady --json lacks $key"; fail=1; }
done
grep -q '"status": "ok"' "$T/stdout" || { echo "FAIL: steady needle not ok"; fail=1; }
grep -q '"force_mean_n": 0.02021316' "$T/stdout" || { echo "FAIL: steady needle force"; cat "$T/stdout"; fail=1; }
n=$((n + 1)); "$V" steady --k 150 --b 0.01 --omega 947 --json >"$T/stdout" 2>"$T/stderr"; rc=$?
[ $rc = 3 ] && grep -q '"status": "below_onset"' "$T/stdout" || { echo "FAIL: steady below onset rc $rc"; cat "$T/stdout"; fail=1; }
n=$((n + 1)); "$V" steady --k 50000 --b 0.01 --omega 1050 >"$T/stdout" 2>"$T/stderr"; rc=$?
[ $rc = 3 ] && grep -q "detaches" "$T/stdout" || { echo "FAIL: steady stiff rc $rc"; cat "$T/stdout"; fail=1; }
expect 2 "missing required flag --omega" -- steady --k 150 --b 0.01
expect 2 "^vibroforce: --mu: mu-static-forward must be > 0 .*without friction" -- steady --k 150 --b 0.01 --omega 1050 --mu 0
expect 2 "^vibroforce: --mu: mu-static-forward must be > 0 .*without friction" -- design --force 0.03 --mu 0
expect 2 "missing required flag --k" -- steady --b 0.01 --omega 1050
expect 2 "^vibroforce: --k: must be > 0 N/m, got -150" -- steady --k -150 --b 0.01 --omega 1050
expect 2 "^vibroforce: --omega: .*lift-off" -- steady --k 150 --b 0.01 --omega 1261
expect_ok steady --params "$T/good.ini"
expect_ok kc --omega 1050 --b 0.01 --json
grep -qE '"status": "ok", "k_c_n_per_m": 1166[0-9]' "$T/stdout" || { echo "FAIL: kc"; cat "$T/stdout"; fail=1; }
n=$((n + 1)); "$V" kc --omega 900 --b 0.01 --json >"$T/stdout" 2>"$T/stderr"; rc=$?
[ $rc = 3 ] && grep -q '"status": "below_onset"' "$T/stdout" || { echo "FAIL: kc below onset"; fail=1; }
expect 2 "missing required flag --b" -- kc --omega 1050
# the k_c curve: bad ranges name the flag and write nothing
KO=(--out "$T/out.csv")
expect 2 "omega-range: LO must be < HI" -- kc --omega-range 1100:1000 --b 0.01 "${KO[@]}"
expect 2 "omega-range: LO must be < HI" -- kc --omega-range 1000:1000 --b 0.01 "${KO[@]}"
expect 2 "omega-range: HI 1300 rad/s is at or above lift-off" -- kc --omega-range 1000:1300 --b 0.01 "${KO[@]}"
expect 2 "omega-range: cannot be given together with --omega" -- kc --omega-range 1000:1100 --omega 1050 --b 0.01 "${KO[@]}"
expect 2 "--json: with --omega-range the curve's CSV goes to stdout" -- kc --omega-range 1000:1100 --b 0.01 --json
expect 2 "b-range: cannot be given together with --b" -- kc --b-range 0:1 --b 0.01 --omega 1050 "${KO[@]}"
expect 2 "omega-range: '1000' is not LO:HI" -- kc --omega-range 1000 --b 0.01 "${KO[@]}"
expect 2 "omega-range: LO: 'x' " -- kc --omega-range x:1100 --b 0.01 "${KO[@]}"
expect 2 "omega-range: HI: 'nan' " -- kc --omega-range 1000:nan --b 0.01 "${KO[@]}"
expect 2 "omega: '0x400' is not a decimal number" -- steady --omega 0x400 --k 150 --b 0.01
expect 2 "omega: ' 0x400' is not a" -- steady --omega " 0x400" --k 150 --b 0.01
expect 2 "START and STOP must be finite numbers" -- sweep --quantity steady --k "lin: 0x384:1000:2" --omega 1000 --b 0.01 --out "$T/out.csv"
expect 2 "b-range: LO must be >= 0" -- kc --b-range -1:1 --omega 1050 "${KO[@]}"
expect 2 "only one of --omega-range and --b-range" -- kc --omega-range 1000:1100 --b-range 0:1 "${KO[@]}"
# a curve with no point (past the damping at which k_c falls to 0) writes
# nothing to stdout, not a header without rows; the strong damping says
# no_permissible_k at a single speed too, not not_converged
expect 3 "no k_c curve over 12:20: .*no_permissible_k" -- kc --b-range 12:20 --omega 1100
[ -s "$T/stdout" ] && { echo "FAIL: kc with no curve wrote to stdout"; fail=1; }
n=$((n + 1))
"$V" kc --omega 1100 --b 12 >"$T/stdout" 2>&1
[ $? = 3 ] && grep -q "no_permissible_k" "$T/stdout" ||
    { echo "FAIL: kc --omega 1100 --b 12 is not no_permissible_k (exit 3)"; fail=1; }
expect 2 "omega-range: HI 950 rad/s is at or below the locomotion onset" -- kc --omega-range 900:950 --b 0.01 "${KO[@]}"
expect 2 "--out: only with --omega-range or --b-range" -- kc --omega 1050 --b 0.01 "${KO[@]}"
expect 2 "missing required flag --b" -- kc --omega-range 1000:1100 "${KO[@]}"
# a LO below the onset is not an error: the curve starts at the onset and says so
n=$((n + 1))
if "$V" kc --omega-range 900:1000 --b 0.01 --out "$T/kcc.csv" >"$T/stdout" 2>"$T/stderr"; then
    head -1 "$T/stdout" | grep -q "from omega = 975.5[0-9]* (onset" &&
        grep -q "the curve starts where k_c falls to 0" "$T/stdout" &&
        [ "$(grep -v '^#' "$T/kcc.csv" | sed -n 2p | cut -d, -f4)" = onset ] &&
        [ "$(tail -1 "$T/kcc.csv" | cut -d, -f1,4)" = "1000,end" ] ||
        { echo "FAIL: kc --omega-range 900:1000"; cat "$T/stdout"; head -6 "$T/kcc.csv"; fail=1; }
else
    echo "FAIL: kc --omega-range 900:1000 exited non-zero"; cat "$T/stderr"; fail=1
fi
# to stdout without --out; the summary goes to stderr
n=$((n + 1))
"$V" kc --b-range 0:1 --omega 1100 >"$T/stdout" 2>"$T/stderr" &&
    grep -q '^omega_rad_s,b_n_s_per_m,k_c_n_per_m,event' "$T/stdout" &&
    grep -q 'points from b = 0 (start' "$T/stderr" &&
    [ "$(tail -1 "$T/stdout" | cut -d, -f2,4)" = "1,end" ] ||
    { echo "FAIL: kc --b-range to stdout"; cat "$T/stderr"; fail=1; }
expect_ok omega --force 0.03 --k 150 --b 0.01 --json
grep -qE '"status": "ok", "omega_rad_s": 1071\.85' "$T/stdout" || { echo "FAIL: omega"; cat "$T/stdout"; fail=1; }
n=$((n + 1)); "$V" omega --force 0.5 --k 150 --b 0.01 --json >"$T/stdout" 2>"$T/stderr"; rc=$?
[ $rc = 3 ] && grep -q '"status": "force_unreachable"' "$T/stdout" || { echo "FAIL: omega unreachable"; fail=1; }
expect 2 "^vibroforce: --force: must be > 0 N, got -1" -- omega --force -1 --k 150 --b 0.01
expect 2 "^vibroforce: --force: must be > 0 N, got 0" -- omega --force 0 --k 150 --b 0.01
expect 2 "^vibroforce: --force: 'x' is not a number" -- omega --force x --k 150 --b 0.01
expect 2 "missing required flag --force" -- omega --k 150 --b 0.01
expect_ok flexure --E 70e9 --length 0.015 --thickness 100e-6 --width 8e-3 --json
grep -q '"k_n_per_m": 41.48148148' "$T/stdout" || { echo "FAIL: flexure Table III"; cat "$T/stdout"; fail=1; }
expect_ok flexure --E 70e9 --length 0.015 --width 8e-3 --k 130 --force-max 0.1 --yield 2.4e8 --json
for key in k_n_per_m E_pa length_m thickness_m width_m stress_pa safety_factor; do
    grep -q "\"$key\": " "$T/stdout" || { echo "FAIL: flexure --json lacks $key"; fail=1; }
done
expect 2 "leave out exactly one.*missing: --thickness, --width" -- flexure --E 70e9 --length 0.015 --k 130
expect 2 "^vibroforce: --k: with all four" -- flexure --E 70e9 --length 0.015 --thickness 1e-4 --width 8e-3 --k 130
expect 2 "flexure: missing --width" -- flexure --E 70e9 --length 0.015 --thickness 1e-4
expect 2 "^vibroforce: --width: must be > 0" -- flexure --E 70e9 --length 0.015 --thickness 1e-4 --width -8e-3
expect 2 "^vibroforce: --yield: needs --force-max" -- flexure --E 70e9 --length 0.015 --thickness 1e-4 --width 8e-3 --yield 2e8

# design
expect_ok design --force 0.03 --json
for key in status k_n_per_m b_n_s_per_m omega_rad_s thickness_m length_m width_m force_mean_n \
    ripple x1_m k_c_n_per_m stress_pa safety_factor active_constraints nlopt_result evaluations; do
    grep -q "\"$key\": " "$T/stdout" || { echo "FAIL: design --json lacks $key"; fail=1; }
done
grep -q '"status": "ok"' "$T/stdout" || { echo "FAIL: default design not ok"; cat "$T/stdout"; fail=1; }
n=$((n + 1)); "$V" design --force 0.5 --json >"$T/stdout" 2>"$T/stderr"; rc=$?
[ $rc = 3 ] && grep -q '"status": "infeasible"' "$T/stdout" && grep -q '"violated_constraint": "force"' "$T/stdout" ||
    { echo "FAIL: design 0.5 N rc $rc"; cat "$T/stdout"; fail=1; }
expect 2 "^vibroforce: --b-range: '0.1:0.01' is inverted" -- design --force 0.03 --b-range 0.1:0.01
expect 2 "^vibroforce: --thickness-range: '1e-4:' is an empty range" -- design --force 0.03 --thickness-range 1e-4:
expect 2 "^vibroforce: --length-range: '0:0.01': LO must be > 0" -- design --force 0.03 --length-range 0:0.01
expect 2 "^vibroforce: --margin: must be in \[0, 1\), got 1" -- design --force 0.03 --margin 1
expect 2 "^vibroforce: --margin: must be in \[0, 1\), got -0.1" -- design --force 0.03 --margin -0.1
expect 2 "^vibroforce: --force-tol: must be >= 0 N, got -0.001" -- design --force 0.03 --force-tol -0.001
expect 2 "^vibroforce: --minimize: 'cost' is not one of ripple, omega, stress" -- design --force 0.03 --minimize cost
expect 2 "^vibroforce: --omega-range: 1300 rad/s is at or above lift-off" -- design --force 0.03 --omega-range 1000:1300
expect 2 "missing required flag --force" -- design --margin 0.2
expect 2 "^vibroforce: --k: design chooses it" -- design --force 0.03 --k 150

# the friction law's flags and keys: kinetic <= static, named; the most
# specific setting wins whatever the order; flags override the file
printf '[platform]\nmu_static = 0.3\nmu_kinetic = 0.4\n' >"$T/kin.ini"
printf '[platform]\nmu_forward = 0.3\nmu_static = 0.4\n' >"$T/tie.ini"
printf '[platform]\nmu_static_forward = 0.6\nmu = 0.55\n[object]\nmu_kinetic = 0.2\n' >"$T/spec.ini"
expect 2 "^vibroforce: --mu-kinetic: mu-kinetic-forward must not exceed mu-static-forward = 0.3" -- onset --mu-static 0.3 --mu-kinetic 0.4
expect 2 "^vibroforce: --mu-kinetic-backward: must not exceed mu-static-backward = 0.5" -- steady --k 150 --b 0.01 --omega 1050 --mu-kinetic-backward 0.6
expect 2 "^vibroforce: --mu-forward and --mu-static both set mu-static-forward" -- onset --mu-forward 0.3 --mu-static 0.4
expect 2 "^vibroforce: --mu-kinetic-backward: must be >= 0, got -1" -- onset --mu-kinetic-backward -1
expect 2 "^vibroforce: --mu-static-forward: 'nan' is not a finite number" -- onset --mu-static-forward nan
expect 2 "^vibroforce: --object-mu-kinetic: must not exceed object-mu-static = 0.5" -- simulate --object-mu-kinetic 0.6 "${O[@]}"
expect 2 "kin.ini:3: \[platform\] mu_kinetic: mu-kinetic-forward must not exceed" -- onset --params "$T/kin.ini"
expect 2 "tie.ini:2: \[platform\] mu_forward and .*tie.ini:3: \[platform\] mu_static both set mu-static-forward" -- onset --params "$T/tie.ini"
expect_ok onset --mu-static-forward 0.45 --mu-forward 0.4 --json
grep -q '"mu_static_forward": 0.45000000000000001, "mu_kinetic_forward": 0.40000000000000002' "$T/stdout" || { echo "FAIL: specific flag before a shorthand"; cat "$T/stdout"; fail=1; }
expect_ok onset --params "$T/spec.ini" --json
grep -q '"mu_static_forward": 0.59999999999999998, "mu_kinetic_forward": 0.55000000000000004, "mu_static_backward": 0.55000000000000004' "$T/stdout" &&
    grep -q '"object_mu_static": 0.55000000000000004, "object_mu_kinetic": 0.20000000000000001' "$T/stdout" ||
    { echo "FAIL: specific key after mu in a file"; cat "$T/stdout"; fail=1; }
expect_ok onset --params "$T/spec.ini" --mu 0.4 --json
grep -q '"mu_static_forward": 0.40000000000000002' "$T/stdout" || { echo "FAIL: --mu over the file's specific key"; cat "$T/stdout"; fail=1; }
expect_ok onset --mu-forward 0.4 --mu-backward 0.6 --json
grep -q '"omega_onset_rad_s": 768.22' "$T/stdout" && grep -q '"locomotion_direction": "forward", "onset_method": "breakaway"' "$T/stdout" ||
    { echo "FAIL: onset with direction-dependent friction"; cat "$T/stdout"; fail=1; }
expect_ok locomotion --omega 900 --mu-forward 0.4 --mu-backward 0.6 --json
for key in status drift_per_cycle_m speed_m_s direction cycle_shape phases; do
    grep -q "\"$key\": " "$T/stdout" || { echo "FAIL: locomotion --json lacks $key"; fail=1; }
done
grep -q '"direction": "forward"' "$T/stdout" || { echo "FAIL: locomotion direction"; cat "$T/stdout"; fail=1; }
expect 2 "missing required flag --omega" -- locomotion --mu 0.4
expect_ok steady --k 7934.14 --b 0.0213199 --omega 1236.61 --mu 0.3 --json
grep -q '"status": "ok"' "$T/stdout" && grep -q '"cycle_shape": "fwd-rev"' "$T/stdout" ||
    { echo "FAIL: continuous slip"; cat "$T/stdout"; fail=1; }
n=$((n + 1)); "$V" steady --k 300 --b 0.02 --omega 800 --mu-forward 0.3 --mu-backward 0.7 --json >"$T/stdout" 2>"$T/stderr"; rc=$?
[ $rc = 3 ] && grep -q '"status": "static_push"' "$T/stdout" && grep -q '"force_static_limit_n": 0.1423' "$T/stdout" ||
    { echo "FAIL: static push rc $rc"; cat "$T/stdout"; fail=1; }

expect_ok --help
expect_ok --version
grep -q "Ceres 2" "$T/stdout" || { echo "FAIL: --version"; fail=1; }
for c in simulate onset locomotion steady kc omega flexure sweep merge design verify fit uq statuses planar; do
    expect_ok "$c" --help
    grep -q "^Usage: vibroforce $c" "$T/stdout" || { echo "FAIL: $c --help"; fail=1; }
    cp "$T/stdout" "$T/help"
    expect_ok "$c" -h
    cmp -s "$T/help" "$T/stdout" || { echo "FAIL: $c -h is not --help"; fail=1; }
    # every flag the help lists is accepted: giving it never says "unknown option"
    for f in $(grep -E -- '^  (-h, )?--' "$T/help" | grep -oE -- '--[a-zA-Z][a-zA-Z0-9-]*' | sort -u); do
        n=$((n + 1))
        # the unknown flag after it stops the run before any work
        (cd "$T" && "$V" "$c" "$f" 1 --zz-not-a-flag >/dev/null 2>"$T/stderr" </dev/null)
        if grep -q "unknown option '$f'" "$T/stderr"; then
            echo "FAIL: $c --help lists $f, which it refuses as unknown"; fail=1
        fi
    done
done
# the defaults the help shows are the ones used: onset's object mass is 0
expect_ok onset --help
grep -q -- "--object-mass KG .*(default 0 kg)" "$T/stdout" || { echo "FAIL: onset help default"; fail=1; }
expect_ok onset --json
grep -q '"object_mass_kg": 0,' "$T/stdout" || { echo "FAIL: onset default object mass"; cat "$T/stdout"; fail=1; }
# a required flag is not shown with a default, and design lists --json once
expect_ok steady --help
grep -q -- "--k N_PER_M .*(required)" "$T/stdout" || { echo "FAIL: steady help --k required"; fail=1; }
expect_ok design --help
[ "$(grep -c -- '--json' "$T/stdout")" = 1 ] || { echo "FAIL: design help lists --json twice"; fail=1; }
grep -qE -- '^  --(k|b|omega) ' "$T/stdout" && { echo "FAIL: design help lists a flag it refuses"; fail=1; }
expect 2 "^vibroforce: --k: design chooses it" -- design --force 0.03 --k 150

# every status token with its meaning, in `vibroforce statuses` and the README
expect_ok statuses
for tok in ok below_onset detaches no_stick static_push not_converged liftoff infeasible \
        unidentifiable precision_lost work_limit; do
    grep -qE "^$tok +[0-9] +[a-z]" "$T/stdout" || { echo "FAIL: statuses lacks $tok"; fail=1; }
done
R="$(dirname "$0")/../README.md"
for tok in $(awk '{print $1}' "$T/stdout"); do
    n=$((n + 1))
    grep -q "^| \`$tok\` |" "$R" || { echo "FAIL: README's status table lacks $tok"; fail=1; }
done

# units: a suffix where it is unambiguous, plain numbers SI, JSON SI
expect_ok steady --k 150 --b 0.01 --omega 10300rpm --json
grep -q '"omega_rad_s": 1078.613' "$T/stdout" || { echo "FAIL: 10300rpm is 1078.6 rad/s"; cat "$T/stdout"; fail=1; }
expect_ok flexure --E 70GPa --length 15mm --thickness 130um --width 8mm --json
cp "$T/stdout" "$T/units.json"
expect_ok flexure --E 70e9 --length 0.015 --thickness 130e-6 --width 0.008 --json
cmp -s "$T/units.json" "$T/stdout" || { echo "FAIL: 70GPa 15mm 130um 8mm are not the SI numbers"; cat "$T/units.json"; fail=1; }
expect_ok flexure --E 70e9 --length 0.015 --thickness 130um --width 8e-3
grep -q "t = 0.00013 m = 130 um" "$T/stdout" || { echo "FAIL: flexure text in um"; cat "$T/stdout"; fail=1; }
expect 2 "^vibroforce: --omega: '10300rmp' has an unknown unit 'rmp' \(accepted units: rad/s, rpm" -- steady --k 150 --b 0.01 --omega 10300rmp
expect 2 "^vibroforce: --thickness: '130 um': write the unit right after the number.*accepted units: m, mm, um" -- flexure --E 70e9 --length 0.015 --thickness 130 um --width 8e-3
expect 2 "^vibroforce: --thickness: '130 um': write the unit right after the number.*accepted units: m, mm, um" -- flexure --E 70e9 --length 0.015 --thickness "130 um" --width 8e-3
expect 2 "^vibroforce: --omega: '1e3rad' has an unknown unit 'rad' \(accepted units: rad/s, rpm" -- steady --k 150 --b 0.01 --omega 1e3rad
expect 2 "^vibroforce: --object-mass: '1kgs' has an unknown unit 'kgs'" -- simulate --object-mass 1kgs "${O[@]}"
expect_ok steady --k 150 --b 0.01 --omega 1050
grep -q "omega = 1050 rad/s = 10026.8 rpm" "$T/stdout" || { echo "FAIL: rpm beside rad/s"; cat "$T/stdout"; fail=1; }

# JSON carries the text's facts, the inputs and the version
expect_ok omega --force 0.03 --k 150 --b 0.01 --json
for key in force_min_n force_max_n x2_m x3_m theta1_rad theta2_rad theta3_rad version model; do
    grep -q "\"$key\": " "$T/stdout" || { echo "FAIL: omega --json lacks $key"; fail=1; }
done
grep -q '"omega_rad_s": 1071.85' "$T/stdout" && grep -q '"model": {[^}]*"omega_rad_s": 1071.85' "$T/stdout" ||
    { echo "FAIL: omega's model record has the speed found"; cat "$T/stdout"; fail=1; }
for c in "onset" "steady --k 150 --b 0.01 --omega 1050" "kc --omega 1050 --b 0.01" \
        "locomotion --omega 900" "simulate --cycles 20" "statuses" \
        "flexure --E 70e9 --length 0.015 --thickness 1e-4 --width 8e-3"; do
    n=$((n + 1))
    $V $c --json >"$T/stdout" 2>/dev/null
    grep -q '"version": "' "$T/stdout" && grep -q '"status": "' "$T/stdout" ||
        { echo "FAIL: $c --json lacks version or status"; fail=1; }
done

# simulate: the peak over the whole run; --cycles below the tail shortens it
# the stiff pin below the onset: it pushes while the platform starts, then
# no more (the tail's max is 0, the run's peak is not)
expect_ok simulate --cycles 400 --json
grep -q '"force_peak_n": ' "$T/stdout" || { echo "FAIL: simulate peak"; fail=1; }
peak=$(grep -o '"force_peak_n": [^,]*' "$T/stdout" | sed 's/.*: //')
fmax=$(grep -o '"force_max_n": [^,]*' "$T/stdout" | sed 's/.*: //')
awk -v p="$peak" -v m="$fmax" 'BEGIN { exit !(m == 0 && p > 0.1) }' ||
    { echo "FAIL: the start-up transient's peak ($peak) should exceed the tail's max ($fmax)"; fail=1; }
expect_ok simulate --cycles 5 --json
grep -q '"tail_cycles": 5' "$T/stdout" || { echo "FAIL: --cycles 5 shortens the tail"; cat "$T/stdout"; fail=1; }
expect 2 "^vibroforce: --tail-cycles: 10 is more than --cycles 5" -- simulate --cycles 5 --tail-cycles 10

# no finite k_c (attached up to the search's ceiling, 1e9 N/m): ok, with
# k_c null in JSON and said so, not a k_c with a failing check beyond it
expect_ok kc --omega 846 --b 0 --mu-forward 0.4 --mu-backward 0.6 --json
grep -q '"status": "ok", "k_c_n_per_m": null, "k_c_unbounded": true' "$T/stdout" ||
    { echo "FAIL: kc with no finite k_c: $(cut -c1-200 "$T/stdout")"; fail=1; }

# kc --force: the permissible stiffness for a target force
expect_ok kc --force 0.03 --b 0.01 --max-ripple 0.02 --json
grep -q '"status": "ok"' "$T/stdout" || { echo "FAIL: kc --force"; cat "$T/stdout"; fail=1; }
khi=$(grep -o '"k_hi_n_per_m": [^,]*' "$T/stdout" | sed 's/.*: //')
krip=$(grep -o '"k_ripple_hi_n_per_m": [^,]*' "$T/stdout" | sed 's/.*: //')
whi=$(grep -o '"at_k_hi": {[^}]*' "$T/stdout" | grep -o '"omega_rad_s": [^,]*' | sed 's/.*: //')
# checked against the tool's independent answers: at k just below k_hi the
# speed for 30 mN is certified, at 1.01 k_hi it is not; k_c at that speed is k_hi
"$V" omega --force 0.03 --k "$(awk -v k="$khi" 'BEGIN{print 0.99*k}')" --b 0.01 >/dev/null 2>&1 ||
    { echo "FAIL: kc --force: 0.99 k_hi has no speed for the force"; fail=1; }
"$V" omega --force 0.03 --k "$(awk -v k="$khi" 'BEGIN{print 1.01*k}')" --b 0.01 >/dev/null 2>&1 &&
    { echo "FAIL: kc --force: 1.01 k_hi has a speed for the force"; fail=1; }
kc=$("$V" kc --omega "$whi" --b 0.01 --json | grep -o '"k_c_n_per_m": [^,]*' | sed 's/.*: //')
awk -v a="$kc" -v b="$khi" 'BEGIN { exit !(a / b > 0.999 && a / b < 1.001) }' ||
    { echo "FAIL: kc --force: k_c at the edge's speed ($kc) is not k_hi ($khi)"; fail=1; }
rip=$("$V" omega --force 0.03 --k "$krip" --b 0.01 --json | grep -o '"ripple": [^,]*' | head -1 | sed 's/.*: //')
awk -v r="$rip" 'BEGIN { exit !(r > 0.0199 && r < 0.0201) }' ||
    { echo "FAIL: kc --force: ripple at k_ripple_hi is $rip, not 0.02"; fail=1; }
expect 2 "^vibroforce: --max-ripple: only with --force" -- kc --omega 1050 --b 0.01 --max-ripple 0.05
expect 2 "^vibroforce: --force: cannot be given together with --omega" -- kc --force 0.03 --b 0.01 --omega 1050

[ $fail = 0 ] && echo "cli: $n checks passed"
exit $fail
