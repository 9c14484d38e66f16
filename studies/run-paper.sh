#!/usr/bin/env bash
# run-paper.sh - the main job: from a fresh clone, install what is missing,
# build, run every study of the paper (studies/*.ini) and the simulations
# of its force traces, draw every figure (plots/*.gp) and print the paper's
# numbers next to the tool's. Everything lands in one folder.
# Usage: studies/run-paper.sh [OUT_DIR]   (default: out/paper)
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/paper}
T0=$(date +%s)

.ci/install-deps.sh
if [ ! -f build/build.ninja ]; then
    meson setup build >/dev/null
fi
meson compile -C build >/dev/null
V=build/src/cli/vibroforce
mkdir -p "$OUT"

# one number from a one-line JSON object: jnum KEY < json
jnum() { grep -o "\"$1\": [^,}]*" | head -1 | sed 's/.*: //'; }
jstr() { grep -o "\"$1\": \"[^\"]*\"" | head -1 | sed 's/.*: "//; s/"$//'; }

echo "== studies (vibroforce sweep) -> $OUT"
for s in studies/*.ini; do
    name=$(basename "$s" .ini)
    grep -q '^\[study\]' "$s" || continue        # the others are model files for simulate
    rm -f "$OUT/$name.csv.partial"
    "$V" sweep --study "$s" --out "$OUT/$name.csv" --quiet
    printf "  %-24s %7d rows\n" "$name" "$(grep -vc '^#' "$OUT/$name.csv" | awk '{print $1 - 1}')"
done

echo "== k_c(omega) traced by continuation, three dampings (vibroforce kc --omega-range)"
for b in 0.001 0.01 0.1; do
    "$V" kc --omega-range onset:liftoff --b "$b" --out "$OUT/kc_vs_omega_b$b.csv" >/dev/null
    printf "  %-24s %7d points\n" "kc_vs_omega_b$b" "$(grep -vc '^#' "$OUT/kc_vs_omega_b$b.csv" | awk '{print $1 - 1}')"
done

echo "== k_c at 900 rad/s against the direction dependence of friction (vibroforce sweep)"
for mf in 0.3 0.4 0.5; do
    # mu_backward = mu_forward + 1e-4 ... 0.32, log-spaced
    list=$(awk -v m="$mf" 'BEGIN { for (i = 0; i < 40; i++) printf "%s%.10g", (i ? "," : ""), m + 1e-4 * 10 ^ (i * 3.5 / 39) }')
    rm -f "$OUT/friction_kc_line_$mf.csv.partial"
    "$V" sweep --quantity kc --omega 900 --b 0.01 --mu-forward "$mf" --mu-backward "$list" \
        --name "friction_kc_line_$mf" --out "$OUT/friction_kc_line_$mf.csv" --quiet
    printf "  %-24s %7d rows\n" "friction_kc_line_$mf" 40
done
rm -f "$OUT/friction_kc_one_mu.csv.partial"
"$V" sweep --quantity kc --omega 900 --b 0.01 --mu lin:0.34:0.39:26 --name friction_kc_one_mu \
    --out "$OUT/friction_kc_one_mu.csv" --quiet
printf "  %-24s %7d rows\n" "friction_kc_one_mu" 26

echo "== simulations (vibroforce simulate)"
"$V" simulate --params studies/trace_needle.ini --cycles 3000 --trace-cycles 5 \
    --samples-per-cycle 400 --out "$OUT/trace_needle.csv" --json >"$OUT/trace_needle.json"
"$V" simulate --params studies/trace_pin.ini --cycles 3000 --trace-cycles 5 \
    --samples-per-cycle 400 --out "$OUT/trace_pin.csv" --json >"$OUT/trace_pin.json"
"$V" simulate --params studies/bounce_object.ini --target object --gap 2e-5 --cycles 60 \
    --samples-per-cycle 200 --out "$OUT/bounce_object.csv" --json >"$OUT/bounce_object.json"
"$V" simulate --params studies/bounce_wall.ini --gap 2e-5 --cycles 60 \
    --samples-per-cycle 200 --out "$OUT/bounce_wall.csv" --json >"$OUT/bounce_wall.json"
echo "  trace_needle, trace_pin, bounce_object, bounce_wall"

echo "== the paper, calibrated (vibroforce fit: studies/paper_calibration.ini, .csv)"
# one friction coefficient, then with the eccentricity; each fitted model
# swept for k_c and the needle's force (plots/fit_paper_calibration.gp)
PC=(--params studies/paper_calibration.ini --data studies/paper_calibration.csv)
pc_json() { grep -o "\"$1\": {[^}]*}" | jnum "$2"; }
"$V" fit "${PC[@]}" --fit mu --json --out "$OUT/paper_calibration_mu.ini" >"$OUT/paper_calibration_mu.json"
"$V" fit "${PC[@]}" --fit mu,r --json --out "$OUT/paper_calibration_mu_r.ini" >"$OUT/paper_calibration_mu_r.json"
pc_mu=$(pc_json parameters mu <"$OUT/paper_calibration_mu.json")
pc_se=$(pc_json standard_errors mu <"$OUT/paper_calibration_mu.json")
pc_chi2=$(jnum chi2 <"$OUT/paper_calibration_mu.json")
# the stated sd of the printed numbers do not cover their scatter: the
# uncertainty scaled by sqrt(chi2 / dof) as well
pc_se_s=$(awk -v s="$pc_se" -v c="$pc_chi2" 'BEGIN { printf "%.6g", s * sqrt(c / 1) }')
pc_lo=$(awk -v m="$pc_mu" -v s="$pc_se_s" 'BEGIN { printf "%.8g", m - 2 * s }')
pc_hi=$(awk -v m="$pc_mu" -v s="$pc_se_s" 'BEGIN { printf "%.8g", m + 2 * s }')
pr_mu=$(pc_json parameters mu <"$OUT/paper_calibration_mu_r.json")
pr_mu_se=$(pc_json standard_errors mu <"$OUT/paper_calibration_mu_r.json")
pr_r=$(pc_json parameters r <"$OUT/paper_calibration_mu_r.json")
pr_r_se=$(pc_json standard_errors r <"$OUT/paper_calibration_mu_r.json")
printf 'mu_fit = %s\nmu_se = %s\nmu_se_scaled = %s\nmu_chi2 = %s\nmur_mu = %s\nmur_mu_se = %s\nmur_r = %s\nmur_r_se = %s\n' \
    "$pc_mu" "$pc_se" "$pc_se_s" "$pc_chi2" "$pr_mu" "$pr_mu_se" "$pr_r" "$pr_r_se" >"$OUT/fit_paper_calibration_vars.gp"
for tag in mu mu_lo mu_hi mu_r; do
    case $tag in
        mu) M=(--params "$OUT/paper_calibration_mu.ini") ;;
        mu_lo) M=(--params studies/paper_calibration.ini --mu "$pc_lo") ;;
        mu_hi) M=(--params studies/paper_calibration.ini --mu "$pc_hi") ;;
        mu_r) M=(--params "$OUT/paper_calibration_mu_r.ini") ;;
    esac
    rm -f "$OUT/paper_calibration_kc_$tag.csv.partial" "$OUT/paper_calibration_force_$tag.csv.partial"
    "$V" sweep --quantity kc --omega lin:790:1010:45 --b 0.01 "${M[@]}" \
        --name "paper_calibration_kc_$tag" --out "$OUT/paper_calibration_kc_$tag.csv" --quiet
    "$V" sweep --quantity steady --k 150 --b 0.01 --omega lin:790:1010:45 "${M[@]}" \
        --name "paper_calibration_force_$tag" --out "$OUT/paper_calibration_force_$tag.csv" --quiet
done
printf "  mu = %s +- %s (%s scaled by chi2/dof = %s); with r: mu = %s +- %s, r = %s +- %s m\n" \
    "$pc_mu" "$pc_se" "$pc_se_s" "$pc_chi2" "$pr_mu" "$pr_mu_se" "$pr_r" "$pr_r_se"

echo "== the planar platform: speed and turning rate over the two motor speeds (vibroforce planar)"
# direction-dependent friction (mu forward 0.4, backward 0.6: the base walks
# at these speeds); motor D and E over 850..1150 rad/s, both senses
PF=(--mu-forward 0.4 --mu-backward 0.6)
for sense in opposite same; do
    "$V" sweep --quantity planar --omega-d lin:850:1150:13 --omega-e lin:850:1150:13 \
        --sense "$sense" "${PF[@]}" --quiet --out "$OUT/planar_map_$sense.csv"
    f="$OUT/planar_map_$sense.csv"
    printf "  %-24s %7d points, %d ok\n" "planar_map_$sense" "$(($(grep -vc '^#' "$f") - 1))" "$(grep -c ",$sense,ok," "$f")"
done
# a steering manoeuvre: straight, a turn with motor D faster, straight
"$V" planar "${PF[@]}" --leg 1000:1000:opposite:300 --leg 1100:900:opposite:900 \
    --leg 1000:1000:opposite:300 --samples-per-cycle 1 --out "$OUT/planar_path.csv" | sed 's/^/  /'

echo "== figures (gnuplot)"
onset=$("$V" onset --json | jnum omega_onset_rad_s)
# the paper's needle design (k = 150, b = 0.01) at the speed that gives it 30 mN here
pw=$("$V" omega --force 0.03 --k 150 --b 0.01 --json)
paper_omega=$(echo "$pw" | jnum omega_rad_s)
paper_ripple=$(echo "$pw" | jnum ripple)
paper_kc=$("$V" kc --omega "$paper_omega" --b 0.01 --json | jnum k_c_n_per_m)
paper_margin=$(awk -v k="$paper_kc" 'BEGIN{printf "%.9f", 1 - 150 / k}')
echo "== the needle under uncertain friction and motors (vibroforce uq)"
# mu ~ U(0.45, 0.55), m and r +- 5 % (uniform), at the speed of 30 mN
UQ=(--k 150 --b 0.01 --omega "$paper_omega" --mu uniform:0.45:0.55
    --m uniform:1.995e-4:2.205e-4 --r uniform:1.6815e-3:1.8585e-3)
rm -f "$OUT/uq_needle.csv.partial"
uqj=$("$V" uq "${UQ[@]}" --samples 4096 --no-kc --out "$OUT/uq_needle.csv" --quiet --json)
echo "$uqj" | grep -o '"force_mean_n": {[^}]*}' | head -1 | grep -o '"p[0-9]*": [^,}]*' |
    sed 's/.*: //' | paste -sd, >"$OUT/uq_needle_q.dat"
printf "  uq_needle                 p_attached %s, F_mean 5-95 %%: %s N\n" \
    "$(echo "$uqj" | jnum p_attached)" "$(cut -d, -f2,4 "$OUT/uq_needle_q.dat" | tr , ' ')"
sj=$("$V" uq "${UQ[@]}" --M uniform:0.114:0.126 --omega "uniform:$(awk -v w="$paper_omega" 'BEGIN{printf "%.10g:%.10g", w - 10, w + 10}')" \
    --samples 1024 --sobol --bootstrap 200 --json)
: >"$OUT/uq_needle_sobol.dat"
for o in force_mean_n ripple; do
    blk=$(echo "$sj" | grep -o "\"$o\": {\"rows_used\"[^}]*}[^}]*}[^}]*}[^}]*}[^}]*}[^}]*}")
    for prm in mu M m r omega; do
        e=$(echo "$blk" | grep -o "\"$prm\": {[^}]*}")
        vals=$(echo "$e" | sed 's/"[a-z_]*": //g; s/[][{}" ]//g; s/^[^,]*://' | cut -d, -f1-6)
        echo "$o,$prm,$vals" >>"$OUT/uq_needle_sobol.dat"
    done
done
echo "  uq_needle_sobol           Sobol' indices of F_mean and ripple, N = 1024 (7168 solves)"

for p in plots/*.gp; do
    case $(basename "$p") in style.gp|ripple_map.gp) continue ;; esac
    gnuplot -e "dir='$OUT'; onset=$onset; paper_omega=$paper_omega; paper_ripple=$paper_ripple; paper_margin=$paper_margin" "$p"
    echo "  $(basename "$p" .gp).png .svg"
done
# every SVG must be well-formed XML (browsers refuse one that is not)
for s in "$OUT"/*.svg; do
    xmllint --noout "$s" || { echo "run-paper: $s is not valid XML" >&2; exit 1; }
done
echo "  every SVG parses as XML (xmllint)"

echo "== the paper's numbers and the tool's (Table I platform, computed now)"
on=$("$V" onset --json)
cmin=$(echo "$on" | jnum omega_c_min_rad_s)
ons=$(echo "$on" | jnum omega_onset_rad_s)
lift=$(echo "$on" | jnum omega_liftoff_rad_s)
kc900=$("$V" kc --omega 900 --b 0.01 --json || true)
kc1050=$("$V" kc --omega 1050 --b 0.01 --json)
kc1200=$("$V" kc --omega 1200 --b 0.01 --json)
st947=$("$V" steady --k 150 --b 0.01 --omega 947 --json || true)
w30=$("$V" omega --force 0.03 --k 150 --b 0.01 --json)
w30s=$(echo "$w30" | jnum omega_rad_s)
rip=$(echo "$w30" | jnum ripple)
fmax=$(echo "$w30" | jnum force_max_certified_n)
flex=$("$V" flexure --E 70e9 --length 0.015 --thickness 100e-6 --width 8e-3 --json)
t130=$("$V" flexure --E 70e9 --length 0.015 --width 8e-3 --k 130 --json | jnum thickness_m)
row() { printf "  %-44s | %-22s | %s\n" "$1" "$2" "$3"; }
row "quantity" "paper" "vibroforce"
row "omega_c_min at M_O = 0 (eq 7, Fig. 5)" "eq 7" "$(printf '%.3f rad/s' "$cmin")"
row "onset of net locomotion" "(not in the paper)" "$(printf '%.3f rad/s' "$ons")"
row "omega_liftoff" "(not in the paper)" "$(printf '%.3f rad/s' "$lift")"
row "k_c at 900 rad/s (Fig. 11)" "980 N/m" "$(echo "$kc900" | jstr status)"
row "k_c at 1050 / 1200 rad/s, b = 0.01" "-" "$(printf '%.0f / %.0f N/m' "$(echo "$kc1050" | jnum k_c_n_per_m)" "$(echo "$kc1200" | jnum k_c_n_per_m)")"
row "F_mean at 947 rad/s, k = 150, b = 0.01" "about 30 mN" "$(echo "$st947" | jstr status)"
row "speed for 30 mN, k = 150, b = 0.01 (eq 31)" "947 rad/s" "$(printf '%.2f rad/s' "$w30s")"
row "ripple at that design" "about 10 % (experiment)" "$(awk -v r="$rip" 'BEGIN{printf "%.2f %%", 100*r}')"
row "largest mean force below lift-off (k = 150)" "300 mN (experiments)" "$(awk -v f="$fmax" 'BEGIN{printf "%.1f mN", 1000*f}')"
row "Table III flexure, eq 35" "130 N/m" "$(printf '%.2f N/m' "$(echo "$flex" | jnum k_n_per_m)")"
row "thickness for 130 N/m (E, l, B of Table III)" "100 um" "$(awk -v t="$t130" 'BEGIN{printf "%.1f um", 1e6*t}')"
an=$("$V" onset --mu-forward 0.4 --mu-backward 0.6 --json)
lo=$("$V" locomotion --omega 900 --mu-forward 0.4 --mu-backward 0.6 --json)
sk=$("$V" onset --mu-static 0.5 --mu-kinetic 0.4 --json)
# where k_c(900 rad/s) crosses 980 N/m: COL of the crossing, interpolated in log k_c
cross980() { grep -v '^#' "$1" | awk -F, -v col="$2" -v off="$3" 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == col) c = i; if ($i == "k_c_n_per_m") kc = i; if ($i == "status") st = i }; next }
    $st == "ok" && $kc + 0 > 0 { x = $c - off; y = log($kc); if (have && (py - log(980)) * (y - log(980)) <= 0) { printf "%.5g", px + (x - px) * (log(980) - py) / (y - py); exit } px = x; py = y; have = 1 }'; }
dmu=$(cross980 "$OUT/friction_kc_line_0.4.csv" mu_backward 0.4)
mu1=$(cross980 "$OUT/friction_kc_one_mu.csv" mu 0)
row "robot walks at 800-900 rad/s (Experiments 1, 2)" "yes" "$(printf 'with mu_f 0.4, mu_b 0.6: from %.1f rad/s, %.3g um per cycle at 900' "$(echo "$an" | jnum omega_onset_rad_s)" "$(awk -v d="$(echo "$lo" | jnum drift_per_cycle_m)" 'BEGIN{print 1e6*d}')")"
row "static 0.5 / kinetic 0.4, one coefficient each" "(not in the paper)" "$(printf 'walks %s from %.1f, forward from %.1f rad/s' "$(echo "$sk" | jstr locomotion_direction)" "$(echo "$sk" | jnum omega_locomotion_rad_s)" "$(echo "$sk" | jnum omega_onset_rad_s)")"
row "k_c = 980 N/m at 900 rad/s (Fig. 11)" "980 N/m" "one coefficient $mu1, or mu_f 0.4 with mu_b higher by $dmu"
dz=$("$V" design --force 0.03 --json)
row "a 30 mN design, minimum ripple (vibroforce design)" "k 130-150 N/m, b 0.01" "$(printf 'k %.3g N/m, b %.2g N s/m, omega %.2f rad/s, ripple %.3f %%' "$(echo "$dz" | jnum k_n_per_m)" "$(echo "$dz" | jnum b_n_s_per_m)" "$(echo "$dz" | jnum omega_rad_s)" "$(awk -v r="$(echo "$dz" | jnum ripple)" 'BEGIN{print 100*r}')")"
echo "== the calibrated model (one coefficient fitted to k_c = 980 N/m at 900 rad/s and 30 mN at 947 rad/s)"
CM=(--params "$OUT/paper_calibration_mu.ini")
# a quantity at mu -+ one scaled standard error: its spread from the fit
spread() { local key="$1"; shift; local a b
    a=$("$V" "$@" --params studies/paper_calibration.ini --mu "$(awk -v m="$pc_mu" -v s="$pc_se_s" 'BEGIN { printf "%.8g", m + s }')" --json | jnum "$key")
    b=$("$V" "$@" --params studies/paper_calibration.ini --mu "$(awk -v m="$pc_mu" -v s="$pc_se_s" 'BEGIN { printf "%.8g", m - s }')" --json | jnum "$key")
    echo "$a $b"; }
con=$("$V" onset "${CM[@]}" --json)
ckc9=$("$V" kc --omega 900 --b 0.01 "${CM[@]}" --json)
ckc9s=$(spread k_c_n_per_m kc --omega 900 --b 0.01)
cst=$("$V" steady --k 150 --b 0.01 --omega 947 "${CM[@]}" --json)
cst_s=$(spread force_mean_n steady --k 150 --b 0.01 --omega 947)
c800=$("$V" steady --k 150 --b 0.01 --omega 800 "${CM[@]}" --json || true)
cw30=$("$V" omega --force 0.03 --k 150 --b 0.01 "${CM[@]}" --json)
ckcs=""
for w in 1000 1050 1100 1200; do ckcs="$ckcs$(printf '%.0f' "$("$V" kc --omega $w --b 0.01 "${CM[@]}" --json | jnum k_c_n_per_m)") / "; done
cdz=$("$V" design --force 0.03 "${CM[@]}" --json)
row "fitted mu (one coefficient, Table I otherwise)" "0.5 (Table I)" "$(printf '%.4f +- %.4f (+- %.4f scaled by chi2 = %.1f for 1 dof)' "$pc_mu" "$pc_se" "$pc_se_s" "$pc_chi2")"
row "omega_c_min / onset / omega_liftoff" "eq 7 / - / -" "$(printf '%.3f / %.3f / %.3f rad/s' "$(echo "$con" | jnum omega_c_min_rad_s)" "$(echo "$con" | jnum omega_onset_rad_s)" "$(echo "$con" | jnum omega_liftoff_rad_s)")"
row "k_c at 900 rad/s (Fig. 11)" "980 N/m" "$(printf '%.0f N/m (%.0f to %.0f at mu -+ 1 scaled sd)' "$(echo "$ckc9" | jnum k_c_n_per_m)" $ckc9s)"
row "k_c at 1000 / 1050 / 1100 / 1200 rad/s" "-" "${ckcs% / } N/m"
row "F_mean at 947 rad/s, k = 150, b = 0.01" "about 30 mN" "$(printf '%.2f mN (%.2f to %.2f)' "$(awk -v f="$(echo "$cst" | jnum force_mean_n)" 'BEGIN{print 1000*f}')" $(echo "$cst_s" | awk '{printf "%.6g %.6g", 1000*$1, 1000*$2}'))"
row "pushing at 800 rad/s (Experiments 1, 2)" "yes" "$(echo "$c800" | jstr status)"
row "speed for 30 mN, k = 150, b = 0.01 (eq 31)" "947 rad/s" "$(printf '%.2f rad/s, ripple %.2f %%' "$(echo "$cw30" | jnum omega_rad_s)" "$(awk -v r="$(echo "$cw30" | jnum ripple)" 'BEGIN{print 100*r}')")"
row "largest mean force below lift-off (k = 150)" "300 mN (experiments)" "$(awk -v f="$(echo "$cw30" | jnum force_max_certified_n)" 'BEGIN{printf "%.1f mN", 1000*f}')"
row "a 30 mN design, minimum ripple" "k 130-150 N/m, b 0.01" "$(printf 'k %.3g N/m, b %.2g N s/m, omega %.2f rad/s, ripple %.3f %%' "$(echo "$cdz" | jnum k_n_per_m)" "$(echo "$cdz" | jnum b_n_s_per_m)" "$(echo "$cdz" | jnum omega_rad_s)" "$(awk -v r="$(echo "$cdz" | jnum ripple)" 'BEGIN{print 100*r}')")"
row "fitted mu and r together (0 dof)" "-" "$(printf 'mu %.3f +- %.3f, r %.3f +- %.3f mm, correlation %.4f' "$pr_mu" "$pr_mu_se" "$(awk -v r="$pr_r" 'BEGIN{print 1000*r}')" "$(awk -v r="$pr_r_se" 'BEGIN{print 1000*r}')" "$(grep -o '"correlation": \[\[[^]]*\]' "$OUT/paper_calibration_mu_r.json" | sed 's/.*, //; s/]//')")"
echo "(see README.md, 'The paper's numbers and the tool's', for why they differ)"
echo "done in $(( $(date +%s) - T0 )) s; CSVs and figures in $OUT"
