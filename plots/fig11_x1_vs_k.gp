# Fig. 11: minimum deformation x1 of the certified steady push versus the
# stiffness, at four speeds (input: fig11_x1_vs_k.csv, quantity steady).
load 'plots/style.gp'
f = dir.'/fig11_x1_vs_k.csv'
x1(w) = (ok(strcol("status")) && column("omega_rad_s") == w) ? 1e6*column("x1_m") : NaN
do for [fmt in "png svg"] {
    if (fmt eq "png") { eval png_term } else { eval svg_term }
    set output dir.'/fig11_x1_vs_k.'.fmt
    set title "Fig. 11: minimum deformation x_1 versus stiffness (b = 0.01 N s/m); x_1 falls to 0 at k_c"
    set xlabel "manipulator stiffness k (N/m)"
    set ylabel "minimum deformation x_1 (μm)"
    set logscale xy
    set format x "10^{%L}"
    set yrange [0.01:*]
    set key right top
    set arrow 1 from 980, graph 0 to 980, graph 1 nohead ls 9
    set label 1 "paper: k_c = 980 N/m at 900 rad/s\n(this model: no steady push below 973.9 rad/s)" at 1050, graph 0.12 front
    plot f using "k_n_per_m":(x1(1000)) with lines ls 1 title "ω = 1000 rad/s", \
         f using "k_n_per_m":(x1(1050)) with lines ls 2 title "ω = 1050 rad/s", \
         f using "k_n_per_m":(x1(1100)) with lines ls 3 title "ω = 1100 rad/s", \
         f using "k_n_per_m":(x1(1200)) with lines ls 4 title "ω = 1200 rad/s"
    unset output
}
