# Fig. 15: mean transmitted force versus motor speed for several
# stiffnesses; the band is F_min..F_max for k = 5000 N/m (input:
# fig15_force_vs_omega.csv, quantity steady).
load 'plots/style.gp'
f = dir.'/fig15_force_vs_omega.csv'
if (!exists("onset")) onset = 973.9
# k is the innermost axis (4 values): the rows of the j-th k are every 4::j
sel(col) = ok(strcol("status")) ? 1000*column(col) : NaN
do for [fmt in "png svg"] {
    if (fmt eq "png") { eval png_term } else { eval svg_term }
    set output dir.'/fig15_force_vs_omega.'.fmt
    set title "Fig. 15: mean force on a wall versus motor speed (certified steady states, b = 0.01 N s/m)"
    set xlabel "motor speed ω (rad/s)"
    set ylabel "force (mN)"
    set xrange [920:1265]
    set yrange [0:180]
    set key right bottom
    set arrow 1 from onset, graph 0 to onset, graph 1 nohead ls 9
    set label 1 sprintf("onset of net locomotion\n%.1f rad/s", onset) at onset + 3, 168 front
    set label 2 "paper: 30 mN\nat 947 rad/s" at 925, 48 front
    # the four k curves lie on top of each other: the figure says so
    set label 3 "the four mean-force curves coincide: the mean force depends\non the speed, hardly on k (k = 5000 N/m lies a little below\nthe others); k changes the ripple, shaded for k = 5000 N/m" at 1005, 150 front
    plot f every 4::3 using "omega_rad_s":(sel("force_min_n")):(sel("force_max_n")) with filledcurves lc rgb "#e2d4f0" title "F_{min}..F_{max}, k = 5000", \
         f every 4::0 using "omega_rad_s":(sel("force_mean_n")) with lines ls 1 title "k = 50 N/m", \
         f every 4::1 using "omega_rad_s":(sel("force_mean_n")) with lines ls 2 dt 2 title "k = 150 N/m", \
         f every 4::2 using "omega_rad_s":(sel("force_mean_n")) with lines ls 3 title "k = 900 N/m", \
         f every 4::3 using "omega_rad_s":(sel("force_mean_n")) with lines ls 4 title "k = 5000 N/m", \
         '+' using (947):(30) every ::0::0 with points pt 5 ps 2 lc rgb "black" title "paper (Figs. 15-17)"
    unset output
}
