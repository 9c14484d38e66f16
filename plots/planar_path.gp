# A steering manoeuvre of the planar platform: straight at 1000 rad/s
# (opposite senses), 900 cycles with motor D at 1100 and E at 900 rad/s,
# straight again; mu forward 0.4, backward 0.6. Input: planar_path.csv
# (vibroforce planar --leg ..., studies/run-paper.sh); the path of the
# centre of mass in mm.
load 'plots/style.gp'
set datafile commentschars "#"
do for [t in "pngcairo svg"] {
    if (t eq "svg") { set terminal svg size 900,700 font ",11"; set output dir.'/planar_path.svg' } \
    else { set terminal pngcairo size 900,700 font ",11"; set output dir.'/planar_path.png' }
    set size ratio -1
    set xlabel "x (mm)"
    set ylabel "y (mm)"
    set title "steering: straight, motor D faster, straight"
    plot dir.'/planar_path.csv' using (1e3*column("x_m")):(1e3*column("y_m")) with lines ls 1 title "centre of mass"
}
