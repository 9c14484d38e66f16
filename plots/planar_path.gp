# A steering manoeuvre of the planar platform: straight at 1000 rad/s
# (opposite senses), 900 cycles with motor D at 1100 and E at 900 rad/s,
# straight again; mu forward 0.4, backward 0.6. Input: planar_path.csv
# (vibroforce planar --leg ..., studies/run-paper.sh). Left: the path of the
# centre of mass (y stretched: the turn is slow); right: the heading.
load 'plots/style.gp'
set datafile commentschars "#"
f = dir.'/planar_path.csv'
unset key
do for [t in "pngcairo svg"] {
    if (t eq "svg") { set terminal svg size 1200,500 font ",11"; set output dir.'/planar_path.svg' } \
    else { set terminal pngcairo size 1200,500 font ",11"; set output dir.'/planar_path.png' }
    set multiplot layout 1,2 title "steering: straight, motor D faster, straight ({/Symbol m}_{forward} 0.4, {/Symbol m}_{backward} 0.6)"
    set xlabel "x (mm)"
    set ylabel "y ({/Symbol m}m)"
    set title "path of the centre of mass (y stretched)"
    plot f using (1e3*column("x_m")):(1e6*column("y_m")) with lines ls 1 notitle
    set xlabel "t (s)"
    set ylabel "yaw (deg)"
    set title "heading"
    plot f using "t_s":(column("yaw_rad")*180/pi) with lines ls 2 notitle
    unset multiplot
}
