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

echo "== figures (gnuplot)"
onset=$("$V" onset --json | jnum omega_onset_rad_s)
# the paper's needle design (k = 150, b = 0.01) at the speed that gives it 30 mN here
pw=$("$V" omega --force 0.03 --k 150 --b 0.01 --json)
paper_omega=$(echo "$pw" | jnum omega_rad_s)
paper_ripple=$(echo "$pw" | jnum ripple)
paper_kc=$("$V" kc --omega "$paper_omega" --b 0.01 --json | jnum k_c_n_per_m)
paper_margin=$(awk -v k="$paper_kc" 'BEGIN{printf "%.9f", 1 - 150 / k}')
for p in plots/*.gp; do
    case $(basename "$p") in style.gp|ripple_map.gp) continue ;; esac
    gnuplot -e "dir='$OUT'; onset=$onset; paper_omega=$paper_omega; paper_ripple=$paper_ripple; paper_margin=$paper_margin" "$p"
    echo "  $(basename "$p" .gp).png .svg"
done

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
dz=$("$V" design --force 0.03 --json)
row "a 30 mN design, minimum ripple (vibroforce design)" "k 130-150 N/m, b 0.01" "$(printf 'k %.3g N/m, b %.2g N s/m, omega %.2f rad/s, ripple %.3f %%' "$(echo "$dz" | jnum k_n_per_m)" "$(echo "$dz" | jnum b_n_s_per_m)" "$(echo "$dz" | jnum omega_rad_s)" "$(awk -v r="$(echo "$dz" | jnum ripple)" 'BEGIN{print 100*r}')")"
echo "(see README.md, 'The paper's numbers and the tool's', for why they differ)"
echo "done in $(( $(date +%s) - T0 )) s; CSVs and figures in $OUT"
