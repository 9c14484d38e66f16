# The permissible range 0 < k < k_c versus the motor speed, three dampings
# (input: kc_vs_omega.csv, quantity kc; onset from vibroforce onset).
load 'plots/style.gp'
f = dir.'/kc_vs_omega.csv'
if (!exists("onset")) onset = 973.9
# omega is the innermost axis: 57 rows for each b (0.001, 0.01, 0.1)
kc(x) = ok(strcol("status")) ? column("k_c_n_per_m") : NaN
# the fill needs its undefined rows undefined in x too
wok(x) = ok(strcol("status")) ? column("omega_rad_s") : NaN
do for [fmt in "png svg"] {
    if (fmt eq "png") { eval png_term } else { eval svg_term }
    set output dir.'/kc_vs_omega.'.fmt
    set title "Critical stiffness k_c: the manipulator stays attached only for k < k_c"
    set xlabel "motor speed {/Symbol w} (rad/s)"
    set ylabel "stiffness k (N/m)"
    set logscale y
    set format y "10^{%L}"
    set xrange [880:1270]
    set yrange [1:1e5]
    set key right bottom
    set arrow 1 from onset, graph 0 to onset, graph 1 nohead ls 9
    set label 1 sprintf("onset of net\nlocomotion\n%.1f rad/s", onset) at onset - 70, 30 front
    set label 2 "no steady push\nbelow the onset" at 890, 4 front
    plot f every ::57::113 using (wok(0)):(1):(kc(0)) with filledcurves lc rgb "#d8f3dc" title "permissible range, b = 0.01", \
         f every ::0::56 using "omega_rad_s":(kc(0)) with lines ls 1 title "k_c, b = 0.001 N s/m", \
         f every ::57::113 using "omega_rad_s":(kc(0)) with lines ls 3 dt 2 title "k_c, b = 0.01 N s/m", \
         f every ::114::170 using "omega_rad_s":(kc(0)) with lines ls 2 title "k_c, b = 0.1 N s/m", \
         '+' using (900):(980) every ::0::0 with points pt 5 ps 2 lc rgb "black" title "paper: k_c = 980 N/m at 900 rad/s"
    unset output
}
