# Figs. 12, 16, 17: the force on a wall over the last cycles of a simulation
# from rest, soft needle against stiff pin at the same speed (inputs:
# trace_needle.csv, trace_pin.csv from vibroforce simulate).
load 'plots/style.gp'
fn = dir.'/trace_needle.csv'
fp = dir.'/trace_pin.csv'
stats fn using "t_s" nooutput
t0 = STATS_min
do for [fmt in "png svg"] {
    if (fmt eq "png") { eval png_term } else { eval svg_term }
    set output dir.'/fig16_force_traces.'.fmt
    set multiplot layout 2,1 title "Figs. 12, 16, 17: force on a wall, last 5 cycles of 3000 from rest, ω = 1071.85 rad/s"
    set xlabel "time (ms)"
    set ylabel "force (mN)"
    set key right top
    set yrange [29.6:30.6]
    plot fn using (1000*(column("t_s") - t0)):(1000*column("force_n")) with lines ls 1 \
         title "needle k = 150 N/m, b = 0.01 N s/m: attached, mean 30 mN"
    set yrange [*:*]
    set ylabel "force (N)"
    plot fp using (1000*(column("t_s") - t0)):"force_n" with lines ls 2 \
         title "stiff pin k = 2.5e6 N/m, b = 200 N s/m (Table II): impulses"
    unset multiplot
    unset output
}
