# Figs. 7-9: the stiff pin of Table II bouncing, against a free 1 g object
# (positions and force) and against a wall (position and velocity)
# (inputs: bounce_object.csv, bounce_wall.csv from vibroforce simulate).
load 'plots/style.gp'
fo = dir.'/bounce_object.csv'
fw = dir.'/bounce_wall.csv'
do for [fmt in "png svg"] {
    if (fmt eq "png") { eval png_term } else { eval svg_term }
    set output dir.'/fig07_bouncing.'.fmt
    set multiplot layout 2,2 title "Figs. 7-9: stiff pin (k = 2.5e6 N/m, b = 200 N s/m), ω = 1071.85 rad/s, from rest 20 μm away"
    set xlabel "time (ms)"
    set key left top
    set ylabel "position (μm)"
    plot fo using (1000*column("t_s")):(1e6*column("x_platform_m")) with lines ls 1 title "manipulator tip", \
         fo using (1000*column("t_s")):(1e6*column("x_object_m")) with lines ls 2 dt 2 title "object (1 g)"
    set ylabel "force on the object (N)"
    # a few impacts, so that each is seen (over the whole run they merge
    # into a solid block)
    set xrange [50:80]
    set xlabel "time (ms), 50 to 80 ms of the run"
    plot fo using (1000*column("t_s")):"force_n" with lines ls 2 title "impulsive, never pulling"
    set autoscale x
    set xlabel "time (ms)"
    set ylabel "tip position (μm)"
    plot fw using (1000*column("t_s")):(1e6*column("x_platform_m")) with lines ls 1 title "against a wall at 0", \
         0 with lines ls 9 title "wall"
    set ylabel "platform velocity (mm/s)"
    plot fw using (1000*column("t_s")):(1000*column("v_platform_m_s")) with lines ls 3 title "velocity"
    unset multiplot
    unset output
}
