# The permissible range 0 < k < k_c versus the motor speed, three dampings,
# each curve traced by pseudo-arclength continuation (vibroforce kc
# --omega-range onset:liftoff; inputs kc_vs_omega_b<B>.csv; onset from
# vibroforce onset). Left: onset to lift-off; right: the few rad/s above
# the onset where k_c falls to 0. The dots are the points the continuation
# took: dense where the curve bends, sparse where it is straight.
load 'plots/style.gp'
f(b) = sprintf('%s/kc_vs_omega_b%s.csv', dir, b)
if (!exists("onset")) onset = 973.9
kc(x) = ok(strcol("status")) ? column("k_c_n_per_m") : NaN
# the fill needs its undefined rows undefined in x too
wok(x) = ok(strcol("status")) ? column("omega_rad_s") : NaN
curves = "f('0.01') using (wok(0)):(1e-2):(kc(0)) with filledcurves lc rgb '#d8f3dc' title 'permissible range, b = 0.01', \
     f('0.001') using 'omega_rad_s':(kc(0)) with linespoints ls 1 ps 0.6 title 'k_c, b = 0.001 N s/m', \
     f('0.01') using 'omega_rad_s':(kc(0)) with linespoints ls 3 dt 2 ps 0.6 title 'k_c, b = 0.01 N s/m', \
     f('0.1') using 'omega_rad_s':(kc(0)) with linespoints ls 2 ps 0.6 title 'k_c, b = 0.1 N s/m'"
do for [fmt in "png svg"] {
    if (fmt eq "png") { eval png_term } else { eval svg_term }
    set output dir.'/kc_vs_omega.'.fmt
    set multiplot layout 1,2 title "Critical stiffness k_c: the manipulator stays attached only for k < k_c"
    set ylabel "stiffness k (N/m)"
    set xlabel "motor speed ω (rad/s)"
    set logscale y
    set format y "10^{%L}"
    set yrange [1e-2:1e5]
    # left: the whole range
    set xrange [880:1270]
    unset key
    set arrow 1 from onset, graph 0 to onset, graph 1 nohead ls 9
    set label 1 sprintf("onset of net\nlocomotion\n%.1f rad/s", onset) at 887, 10 front
    set label 2 "no steady push\nbelow the onset" at 887, 0.05 front
    set label 4 "paper: k_c = 980 N/m\nat 900 rad/s" at 890, 5000 front
    eval "plot ".curves.", '+' using (900):(980) every ::0::0 with points pt 5 ps 2 lc rgb 'black' notitle"
    # right: where k_c falls to 0
    set xrange [onset - 1:onset + 7]
    set xtics 2
    set key left top
    unset label 1
    unset label 2
    unset label 4
    set label 3 "k_c falls to 0 above the onset:\nthe damper's force b v during\nthe slips alone opens the\ncontact of a soft spring" at onset - 0.9, 2500 front
    eval "plot ".curves
    unset multiplot
    unset output
}
