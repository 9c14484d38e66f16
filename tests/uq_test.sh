#!/usr/bin/env bash
# uq_test.sh - `vibroforce uq`, `sweep --points` and `design --robust` from
# the command line (issue 10): every bad input exits 2 with one line naming
# the flag or the file, line and column, and writes no output file; the
# result is byte-identical for any --threads, after an interruption and
# --resume, and from shards merged; the JSON has the promised keys; Sobol'
# points and plain Monte Carlo agree within their intervals; a covariance
# file of `vibroforce fit` is read.
# Usage: uq_test.sh PATH/TO/vibroforce
set -u
V="$1"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
n=0
W=1071.8501949072981
A=(--k 150 --b 0.01 --omega "$W" --mu uniform:0.45:0.55 --m normal:2.1e-4:5.25e-6
   --r normal:1.77e-3:4.425e-5)
jnum() { grep -o "\"$1\": [^,}]*" | head -1 | sed 's/.*: //'; }
check() { n=$((n + 1)); if ! eval "$1"; then echo "FAIL: $2"; fail=1; fi; }

# expect RC PATTERN -- ARGS...: exit RC, one stderr line matching PATTERN,
# no --out file, no partial file
expect() {
    local rc="$1" pat="$2"
    shift 3
    n=$((n + 1))
    rm -f "$T"/out.csv*
    "$V" "$@" --out "$T/out.csv" >"$T/stdout" 2>"$T/stderr"
    local got=$?
    if [ "$got" != "$rc" ] || ! grep -qE -- "$pat" "$T/stderr" || [ "$(wc -l <"$T/stderr")" != 1 ] ||
        ls "$T"/out.csv* >/dev/null 2>&1; then
        echo "FAIL: vibroforce $* -> rc $got (want $rc), stderr:"
        sed 's/^/    /' "$T/stderr"
        echo "    (want /$pat/ on one line, no output file)"
        fail=1
    fi
}

U=(uq --k 150 --b 0.01 --omega "$W" --samples 16)
expect 2 "^vibroforce: --mu: 'gauss' is not a distribution" -- "${U[@]}" --mu gauss:1:2
expect 2 "^vibroforce: --m: normal:MEAN:SD: SD must be > 0" -- "${U[@]}" --m normal:2e-4:0
expect 2 "^vibroforce: --m: normal:MEAN:SD: SD must be > 0" -- "${U[@]}" --m normal:2e-4:-1e-6
expect 2 "^vibroforce: --mu: uniform:LO:HI: LO must be below HI" -- "${U[@]}" --mu uniform:0.5:0.4
expect 2 "^vibroforce: --mu: truncnormal.*LO must be below HI" -- "${U[@]}" --mu truncnormal:0.5:0.1:0.6:0.4
expect 2 "^vibroforce: --mu: triangular:LO:MODE:HI: MODE 0.6 is outside" -- "${U[@]}" --mu triangular:0.4:0.6:0.5
expect 2 "^vibroforce: --M: lognormal.*GSD .* must be > 1" -- "${U[@]}" --M lognormal:0.12:0.9
expect 2 "^vibroforce: --mu: needs uniform:LO:HI: 2 numbers, got 1" -- "${U[@]}" --mu uniform:0.4
expect 2 "^vibroforce: --mu: uniform:LO:HI: field 2 'x' is not a finite number" -- "${U[@]}" --mu uniform:0.4:x
expect 2 "^vibroforce: --object-mass: object-mass cannot be uncertain here: the steady push" -- "${U[@]}" --object-mass uniform:0:1e-3
expect 2 "^vibroforce: --object-mu: object-mu cannot be uncertain" -- "${U[@]}" --object-mu uniform:0.4:0.5
expect 2 "^vibroforce: --samples: .*at least 1 sample" -- "${U[@]}" --mu uniform:0.45:0.55 --samples 0
expect 2 "^vibroforce: --sampling: 'lhs' is not sobol or mc" -- "${U[@]}" --mu uniform:0.45:0.55 --sampling lhs
expect 2 "^vibroforce: no uncertain parameter" -- "${U[@]}"
expect 2 "^vibroforce: --mu-forward: mu and mu-forward|name the same" -- "${U[@]}" --mu-static uniform:0.4:0.5 --mu-kinetic uniform:0.4:0.5 --mu-forward uniform:0.4:0.5
printf '[uncertain]\nmu = uniform:0.45:0.55\nm = normal:2e-4:0\n' >"$T/u.ini"
expect 2 "^vibroforce: $T/u.ini:3: .*SD must be > 0" -- "${U[@]}" --study "$T/u.ini"
printf '[uncertain]\nfoo = uniform:0:1\n' >"$T/u2.ini"
expect 2 "^vibroforce: $T/u2.ini:2: " -- "${U[@]}" --study "$T/u2.ini"
# covariance files as vibroforce fit writes them
cat >"$T/fit.ini" <<'INI'
; written by vibroforce fit
;@fit parameters = mu r
;@fit value mu = 0.5
;@fit value r = 0.00177
;@fit standard_error mu = 0.01
;@fit standard_error r = 2e-5
;@fit covariance mu mu = 1e-4
;@fit covariance mu r = 1e-7
;@fit covariance r r = 4e-10
;@fit chi2 = 3.2
;@fit dof = 7

[platform]
mu = 0.5
r = 0.00177
INI
sed 's/covariance mu r = 1e-7/covariance mu r = 3e-7/' "$T/fit.ini" >"$T/npd.ini"
sed 's/parameters = mu r/parameters = mu rr/' "$T/fit.ini" >"$T/unk.ini"
sed 's/covariance r r = 4e-10/covariance r k = 4e-10/' "$T/fit.ini" >"$T/unk2.ini"
expect 2 "^vibroforce: $T/npd.ini: the covariance is not positive definite" -- "${U[@]}" --covariance "$T/npd.ini"
expect 2 "^vibroforce: $T/unk.ini:2: column 23: 'rr' is not a model parameter" -- "${U[@]}" --covariance "$T/unk.ini"
expect 2 "^vibroforce: $T/unk2.ini:9: column 20: 'k' is not one of the fitted parameters" -- "${U[@]}" --covariance "$T/unk2.ini"
expect 1 "^vibroforce: --covariance: .*nothing.ini" -- "${U[@]}" --covariance "$T/nothing.ini"
# points files
printf 'mu,omega\n0.5,1050\n0.5\n' >"$T/p1.csv"
printf 'mu,omega\n0.5,1050\n0.5,1e3x\n' >"$T/p2.csv"
printf 'mu,omegaa\n0.5,1050\n' >"$T/p3.csv"
printf 'mu,omega\n0.5,1050,3\n' >"$T/p4.csv"
printf 'mu,omega\n0.5,\n' >"$T/p5.csv"
printf 'mu,m\n0.5,2.1e-4\n' >"$T/ok.csv"
S=(sweep --quantity steady --k 150 --b 0.01)
expect 2 "^vibroforce: $T/p1.csv:3: column 2 \(omega\) is missing" -- "${S[@]}" --points "$T/p1.csv"
expect 2 "^vibroforce: $T/p2.csv:3: column 2 \(omega\): '1e3x' is not a finite number" -- "${S[@]}" --points "$T/p2.csv"
expect 2 "^vibroforce: $T/p3.csv:1: column 2: 'omegaa' is not a model parameter" -- "${S[@]}" --points "$T/p3.csv"
expect 2 "^vibroforce: $T/p4.csv:2: column 3: more cells" -- "${S[@]}" --points "$T/p4.csv"
expect 2 "^vibroforce: $T/p5.csv:2: column 2 \(omega\): '' is empty" -- "${S[@]}" --points "$T/p5.csv"
expect 2 "^vibroforce: --omega: has 2 values, and a study of points" -- "${S[@]}" --points "$T/ok.csv" --omega 1000,1100
expect 2 "^vibroforce: --mu: names a field that the points' column mu gives too" -- "${S[@]}" --points "$T/ok.csv" --omega 1050 --mu 0.3
# design --robust
D=(design --force 0.03 --robust --mu uniform:0.45:0.55 --robust-samples 8 --starts 1)
n=$((n + 1))
"$V" design --force 0.03 --mu uniform:0.45:0.55 >/dev/null 2>"$T/stderr"; rc=$?
[ $rc = 2 ] && grep -q "need --robust" "$T/stderr" || { echo "FAIL: a distribution without --robust (rc $rc)"; fail=1; }
for bad in "--p-attached 1" "--p-attached 0" "--force-quantiles 0.9:0.1" "--robust-samples 1"; do
    n=$((n + 1))
    # shellcheck disable=SC2086
    "$V" "${D[@]}" $bad >/dev/null 2>"$T/stderr"; rc=$?
    [ $rc = 2 ] && [ "$(wc -l <"$T/stderr")" = 1 ] || { echo "FAIL: design $bad (rc $rc)"; cat "$T/stderr"; fail=1; }
done
n=$((n + 1))
"$V" design --force 0.03 --robust --k uniform:1:2 >/dev/null 2>"$T/stderr"; rc=$?
[ $rc = 2 ] || { echo "FAIL: design --robust with an uncertain k (rc $rc)"; fail=1; }

# the one option table: --sobol and --morris refused together in either
# order, unit suffixes on the numbers beside the distributions, -h is --help
expect 2 "^vibroforce: uq: --sobol and --morris are two different studies" -- "${U[@]}" --mu uniform:0.45:0.55 --sobol --morris
expect 2 "^vibroforce: uq: --sobol and --morris are two different studies" -- "${U[@]}" --mu uniform:0.45:0.55 --morris --sobol
expect 2 "^vibroforce: --omega: '1e4rmp' has an unknown unit 'rmp'" -- uq --k 150 --b 0.01 --omega 1e4rmp --samples 16 --mu uniform:0.45:0.55
expect 2 "^vibroforce: uq: unknown option '--bogus' \(see 'vibroforce uq --help'\)" -- "${U[@]}" --bogus
"$V" uq --k 150 --b 10mN/m --omega "$W" --mu uniform:0.45:0.55 --samples 16 >/dev/null 2>"$T/stderr"; rc=$?
check "[ $rc = 2 ] && grep -q -- '--b: .*unknown unit' '$T/stderr'" "uq --b 10mN/m is not refused as an unknown unit"
"$V" uq --k 0.15N/mm --b 0.01 --omega "$W" --m 210mg --mu uniform:0.45:0.55 --samples 32 --json >"$T/ju" 2>&1
"$V" uq --k 150 --b 0.01 --omega "$W" --m 2.1e-4 --mu uniform:0.45:0.55 --samples 32 --json >"$T/js0" 2>&1
check "grep -q '\"status\": \"ok\"' '$T/ju' && cmp -s '$T/ju' '$T/js0'" "uq: 0.15N/mm and 210mg are not the SI numbers"
"$V" uq -h >"$T/h1"; "$V" uq --help >"$T/h2"
check "cmp -s '$T/h1' '$T/h2' && grep -q -- '--covariance FILE' '$T/h1' && grep -q -- '--k N_PER_M .*required' '$T/h1'" "uq -h"
"$V" design -h >"$T/h1"
check "grep -q -- '--robust ' '$T/h1' && grep -q -- '--p-attached P' '$T/h1' && grep -q -- '--check-samples N' '$T/h1'" "design -h lacks --robust and its settings"
"$V" sweep -h >"$T/h1"
check "grep -q -- '--points FILE.csv' '$T/h1'" "sweep -h lacks --points"

# the most specific setting wins against a grid or a distribution of a
# broader one too: each row is what steady gives with both settings
fcol() { grep -v '^#' "$1" | awk -F, -v r="$2" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "force_mean_n") c = i } NR == r + 2 { print $c }'; }
"$V" sweep --quantity steady --k 150 --b 0.01 --omega 1000 --mu-backward lin:0.5:0.6:2 \
    --mu-static-backward 0.7 --quiet --out "$T/spec.csv"
one=$("$V" steady --k 150 --b 0.01 --omega 1000 --mu-backward 0.6 --mu-static-backward 0.7 --json | jnum force_mean_n)
check "[ \"\$(fcol '$T/spec.csv' 1)\" = '$one' ]" "sweep: --mu-static-backward 0.7 lost to the --mu-backward grid"
"$V" uq --k 150 --b 0.01 --omega 1000 --mu-backward uniform:0.5:0.6 --mu-static-backward 0.7 \
    --samples 4 --no-kc --quiet --out "$T/specu.csv" >/dev/null
mb=$(grep -v '^#' "$T/specu.csv" | sed -n 3p | cut -d, -f6)
one=$("$V" steady --k 150 --b 0.01 --omega 1000 --mu-backward "$mb" --mu-static-backward 0.7 --json | jnum force_mean_n)
check "[ -n '$mb' ] && [ \"\$(fcol '$T/specu.csv' 1)\" = '$one' ]" "uq: --mu-static-backward 0.7 lost to the --mu-backward distribution"
"$V" sweep --quantity kc --omega 1000 --b 0.01 --mu-backward lin:0.3:0.7:3 --mu-static-backward 0.2 \
    --out "$T/bad.csv" 2>/dev/null
rc=$?
check "[ $rc = 2 ] && [ ! -e '$T/bad.csv' ]" "sweep: kinetic above the more specific static coefficient is not refused"

# the result does not depend on the threads; the file is the sweep's
"$V" uq "${A[@]}" --samples 300 --threads 1 --json >"$T/j1" 2>&1
"$V" uq "${A[@]}" --samples 300 --threads 2 --json >"$T/j2" 2>&1
check "cmp -s '$T/j1' '$T/j2'" "uq --json differs between 1 and 2 threads"
for k in status samples p_attached p_attached_ci quantiles status_counts; do
    check "grep -q '\"$k\": ' '$T/j1'" "uq --json lacks key $k"
done
check "[ \"\$(jnum samples <'$T/j1')\" = 300 ]" "uq --json: samples is not 300"
"$V" uq "${A[@]}" --samples 300 --threads 2 --out "$T/a.csv" --quiet >"$T/t2"
"$V" uq "${A[@]}" --samples 300 --threads 1 --out "$T/b.csv" --quiet >"$T/t1"
check "cmp -s '$T/a.csv' '$T/b.csv'" "uq --out differs between 1 and 2 threads"
check "cmp -s '$T/t1' '$T/t2'" "the summary read back differs between threads"
check "'$V' verify '$T/a.csv' >/dev/null" "uq --out does not verify"
check "[ \"\$(grep -vc '^#' '$T/a.csv')\" = 301 ]" "uq --out has not 300 rows and a column line"
"$V" uq "${A[@]}" --samples 300 --shard 1/3 --out "$T/s1.csv" --quiet >/dev/null
"$V" uq "${A[@]}" --samples 300 --shard 2/3 --out "$T/s2.csv" --quiet >/dev/null
"$V" uq "${A[@]}" --samples 300 --shard 3/3 --out "$T/s3.csv" --quiet >/dev/null
"$V" merge "$T/m.csv" "$T/s1.csv" "$T/s2.csv" "$T/s3.csv" >/dev/null
check "cmp -s '$T/m.csv' '$T/a.csv'" "uq shards merged differ from one run"
# interrupted, then resumed: the same bytes and the same summary
timeout --preserve-status -s INT 1 "$V" uq "${A[@]}" --samples 3000 --threads 2 --out "$T/r.csv" --quiet >/dev/null 2>&1
rc=$?
"$V" uq "${A[@]}" --samples 3000 --threads 2 --out "$T/r.csv" --resume --quiet >"$T/tr" 2>/dev/null
"$V" uq "${A[@]}" --samples 3000 --threads 2 --out "$T/r2.csv" --quiet >"$T/tr2"
check "[ $rc = 130 ] || [ $rc = 0 ]" "an interrupted uq exited $rc"
check "cmp -s '$T/r.csv' '$T/r2.csv'" "uq --resume differs from an uninterrupted run"
check "cmp -s '$T/tr' '$T/tr2'" "the summary after --resume differs"
# interrupted without --out: it says that nothing is kept, exits 130, and
# with --json prints an object that says so
timeout --preserve-status -s INT 1 "$V" uq "${A[@]}" --samples 262144 --threads 2 --json >"$T/ij" 2>"$T/ie"
irc=$?
check "[ $irc = 130 ] && grep -q 'nothing is kept without --out' '$T/ie' && grep -q '\"status\": \"interrupted\"' '$T/ij'" \
    "an interrupted uq without --out exited $irc with '$(cat "$T/ie")'"
# sweep --points of a uq file's own samples gives its rows' numbers: to
# the solver's accuracy (1e-9 relative), since uq starts every sample
# from the nominal state and a sweep from the row before
awk -F, '/^index,/{for(i=1;i<=NF;i++) c[$i]=i; print "mu,m,r"; next} /^[0-9]/{print $c["mu"]","$c["m_kg"]","$c["r_m"]}' "$T/a.csv" >"$T/pts.csv"
"$V" sweep --quantity steady --k 150 --b 0.01 --omega "$W" --points "$T/pts.csv" --out "$T/pp.csv" --quiet
check "paste -d, <(awk -F, '/^[0-9]/{print \$15}' '$T/pp.csv') <(awk -F, '/^[0-9]/{print \$15}' '$T/a.csv') |
       awk -F, '{n++; d = \$1 / \$2 - 1; if (d < 0) d = -d; if (!(d <= 1e-9)) bad++} END {exit !(n == 300 && bad == 0)}'" \
    "sweep --points of the uq samples gives other F_mean"
# Sobol' points and Monte Carlo: the medians of F_mean within 3 % (both
# estimates of one number; MC's standard error at 2000 samples is ~1 %)
qs=$("$V" uq "${A[@]}" --samples 2048 --no-kc --json | grep -o '"p50": [^,}]*' | head -1 | sed 's/.*: //')
qm=$("$V" uq "${A[@]}" --samples 2048 --no-kc --sampling mc --seed 5 --json | grep -o '"p50": [^,}]*' | head -1 | sed 's/.*: //')
check "awk -v a='$qs' -v b='$qm' 'BEGIN{exit !(a > 0 && (a - b) / a < 0.03 && (b - a) / a < 0.03)}'" \
    "median F_mean: Sobol' $qs, MC $qm"
# the covariance of a fit
"$V" uq --k 150 --b 0.01 --omega "$W" --covariance "$T/fit.ini" --samples 64 --json >"$T/jc" 2>&1
check "grep -q 'jointly normal (mu r)' '$T/jc' && grep -q '\"status\": \"ok\"' '$T/jc'" "uq --covariance"
# Sobol' and Morris run and name every input
"$V" uq "${A[@]}" --samples 128 --sobol --bootstrap 50 --json >"$T/js" 2>&1
check "grep -q '\"sobol\": {\"force_mean_n\": {\"rows_used\"' '$T/js' && grep -q '\"r\": {\"first\"' '$T/js'" "uq --sobol JSON"
"$V" uq "${A[@]}" --samples 8 --morris --json >"$T/jm" 2>&1
check "grep -q '\"mu_star\"' '$T/jm'" "uq --morris JSON"
# a distribution stands for the number: --k uniform alone is enough, and
# the header says k is uncertain instead of printing its default
"$V" uq --k uniform:100:200 --b 0.01 --omega 1071.85 --samples 8 --no-kc >"$T/ku" 2>&1
rc=$?
check "[ $rc = 0 ] && grep -q 'uq at k = uncertain' '$T/ku'" "uq --k uniform:... alone"
echo "$n checks"
[ $fail = 0 ] && echo "$n passed, 0 failed"
exit $fail
