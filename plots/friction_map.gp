# Friction as real robots have it: where the platform walks forward and its
# critical stiffness at the paper's 900 rad/s, over direction-dependent
# Coulomb friction (static = kinetic each way). Inputs: friction_onset.csv
# (quantity onset) and friction_kc_900.csv (quantity kc, b = 0.01 N s/m),
# both mu-forward x mu-backward = lin:0.3:0.7:41, mu-forward innermost; and
# friction_kc_line_MU.csv (kc at 900 rad/s, mu-forward MU, mu-backward
# MU + a log-spaced offset) for MU = 0.3, 0.4, 0.5.
load 'plots/style.gp'
fo = dir.'/friction_onset.csv'
fk = dir.'/friction_kc_900.csv'
n = 41
h = 0.2 / (n - 1)        # half a cell
# copies with a blank line after each row of the grid, for contouring
# a contour table (whitespace, blank-line segments) as CSV with a header
csv(f) = sprintf("< awk 'BEGIN{print \"x,y,z\"} /^#/{next} NF==0{print; next} {print $1\",\"$2\",\"$3}' %s", f)
grid(f) = sprintf("< awk '/^#/{next} !seen{seen=1; print; next} {print; if (++c %% %d == 0) print \"\"}' %s", n, f)
unset grid
set size ratio -1
set xrange [0.3 - h:0.7 + h]
set yrange [0.3 - h:0.7 + h]
set xtics 0.1
set ytics 0.1
set xlabel "forward coefficient μ_{forward}"
set ylabel "backward coefficient μ_{backward}"
st(s) = strcol("status") eq s
# k_c for the colour scale: "inf" (attached up to 1e9 N/m) at its top
kcv(x) = !st("ok") ? NaN : (strcol("k_c_n_per_m") eq "inf" ? 1e6 : (column("k_c_n_per_m") > 1e6 ? 1e6 : column("k_c_n_per_m")))
# the contours, into tables (whitespace-separated x y z, blank-line segments)
set contour base
unset surface
set view map
set table dir.'/friction_onset_900.dat'
set cntrparam levels discrete 900
splot grid(fo) using "mu_forward":"mu_backward":(st("ok") ? column("omega_onset_rad_s") : NaN) with lines notitle
unset table
set table dir.'/friction_kc_980.dat'
set cntrparam levels discrete log10(980)
splot grid(fk) using "mu_forward":"mu_backward":(st("ok") ? log10(column("k_c_n_per_m")) : NaN) with lines notitle
unset table
unset contour
set surface
kcmap = sprintf("'%s' using \"mu_forward\":\"mu_backward\":(column(\"mu_forward\")-h):(column(\"mu_forward\")+h):(column(\"mu_backward\")-h):(column(\"mu_backward\")+h)", fk)
line(m) = sprintf("%s/friction_kc_line_%s.csv", dir, m)
do for [fmt in "png svg"] {
    if (fmt eq "png") { set terminal pngcairo size 1500,1400 font "Sans,13" enhanced } \
    else { set terminal svg size 1500,1400 font "Sans,13" enhanced dynamic background "#ffffff" }
    set output dir.'/friction_map.'.fmt
    set multiplot title "Direction-dependent friction (static = kinetic each way), Table I platform" font ",15"
    set key below Left reverse width -8 maxrows 2 samplen 2
    # top left: where forward locomotion begins
    set origin 0.0, 0.42
    set size 0.5, 0.55
    set size ratio -1
    set title "speed at which the free platform starts to walk forward"
    set palette defined (0 "#0d0887", 1 "#7e03a8", 2 "#cc4778", 3 "#f89540", 4 "#f0f921")
    set cbrange [750:1270]
    set cblabel "forward onset ω_{onset} (rad/s)"
    plot fo using "mu_forward":"mu_backward":(column("mu_forward")-h):(column("mu_forward")+h):(column("mu_backward")-h):(column("mu_backward")+h):(st("ok") ? column("omega_onset_rad_s") : NaN) \
            with boxxyerror fs solid 1.0 noborder lc palette notitle, \
         fo using (st("no_locomotion") ? column("mu_forward") : NaN):"mu_backward":(column("mu_forward")-h):(column("mu_forward")+h):(column("mu_backward")-h):(column("mu_backward")+h) \
            with boxxyerror fs solid 1.0 noborder lc rgb "#9e9e9e" title "no forward locomotion", \
         csv(dir.'/friction_onset_900.dat') using 1:2 with lines lw 3.5 lc rgb "#00e5ff" title "ω_{onset} = 900 rad/s (walks at 900 above-left)", \
         x with lines dt 2 lw 1.5 lc rgb "#333333" title "one coefficient", \
         '+' using (0.5):(0.5) every ::0::0 with points pt 7 ps 2 lc rgb "black" title "Table I (μ = 0.5)"
    # top right: k_c at 900 rad/s
    set origin 0.5, 0.42
    set title "critical stiffness k_c at 900 rad/s, b = 0.01 N s/m"
    set logscale cb
    set cbrange [100:1e6]
    set format cb "10^{%L}"
    set cblabel "k_c (N/m; top colour: 10^6 or more, or no finite k_c)"
    set palette defined (0 "#440154", 1 "#3b528b", 2 "#21918c", 3 "#5ec962", 4 "#fde725")
    plot fk using "mu_forward":"mu_backward":(column("mu_forward")-h):(column("mu_forward")+h):(column("mu_backward")-h):(column("mu_backward")+h):(kcv(0)) \
            with boxxyerror fs solid 1.0 noborder lc palette notitle, \
         fk using (st("below_onset") ? column("mu_forward") : NaN):"mu_backward":(column("mu_forward")-h):(column("mu_forward")+h):(column("mu_backward")-h):(column("mu_backward")+h) \
            with boxxyerror fs solid 1.0 noborder lc rgb "#d9d9d9" title "no push: below the forward onset", \
         fk using (st("static_push") ? column("mu_forward") : NaN):"mu_backward":(column("mu_forward")-h):(column("mu_forward")+h):(column("mu_backward")-h):(column("mu_backward")+h) \
            with boxxyerror fs solid 1.0 noborder lc rgb "#f4a261" title "static push: never slips back", \
         csv(dir.'/friction_kc_980.dat') using 1:2 with lines lw 3.5 lc rgb "#d62728" title "k_c = 980 N/m (paper, Fig. 11)", \
         x with lines dt 2 lw 1.5 lc rgb "#333333" title "one coefficient"
    unset logscale cb
    unset format cb
    unset colorbox
    # bottom: k_c against the direction dependence, where the map is too coarse
    set origin 0.05, 0.0
    set size 0.9, 0.40
    set size noratio
    set title "k_c at 900 rad/s rises steeply from the onset: a backward coefficient higher by a few 0.001 gives the paper's 980 N/m"
    set xlabel "direction dependence μ_{backward} - μ_{forward}"
    set ylabel "k_c at 900 rad/s (N/m)"
    set logscale xy
    set format x "10^{%L}"
    set format y "10^{%L}"
    set xrange [1e-4:0.35]
    set yrange [10:1e6]
    set xtics auto
    set ytics auto
    set grid lw 0.6 lc rgb "#d0d0d0"
    set key inside left top Left reverse width 0 maxrows 5 opaque box
    d(m) = column("mu_backward") - m
    kcl(x) = st("ok") ? column("k_c_n_per_m") : NaN
    plot line("0.3") using (d(0.3)):(kcl(0)) with linespoints ls 1 title "μ_{forward} = 0.3 (one coefficient already walks at 900 rad/s: k_c = 5320 N/m at 0)", \
         line("0.4") using (d(0.4)):(kcl(0)) with linespoints ls 2 title "μ_{forward} = 0.4", \
         line("0.5") using (d(0.5)):(kcl(0)) with linespoints ls 3 title "μ_{forward} = 0.5 (Table I's μ)", \
         980 with lines ls 9 lw 2 title "k_c = 980 N/m (paper, Fig. 11)"
    unset multiplot
    unset output
    unset logscale xy
    unset format x
    unset format y
    set format x "% h"
    set format y "% h"
    unset grid
}
