# ripple_map.gp - the heat map shared by ripple_k_b.gp and ripple_k_omega.gp:
# certified points coloured by ripple (log scale), every other point by its
# status, with a legend naming the statuses present. Expects f, ycol,
# rx (ratio between neighbouring k), dy (half-height of a cell: a ratio if
# ylog, an offset otherwise), ylog, out, the ranges xr and yr ("[lo:hi]")
# and the title and labels set.
unset grid
statuses = "detaches no_stick not_converged phase_order no_reverse_slip velocity_sign stick_violated below_onset"
set logscale cb
set cbrange [0.1:100]
set cblabel "ripple of the certified points (F_{max} - F_{min}) / F_{mean} (%)"
# values above 100 % take the top colour: the bar says so
set cbtics ("0.1" 0.1, "1" 1, "10" 10, "≥ 100" 100)
set palette defined (0 "#440154", 1 "#3b528b", 2 "#21918c", 3 "#5ec962", 4 "#fde725")
# the legend (statuses only: the colour bar is the key of the certified
# points) below the map, so that the map takes the width of the canvas
set key outside bottom center horizontal maxrows 2 samplen 1.5
set rmargin at screen 0.86
set bmargin 6
# each cell a little larger than its share, so that neighbours overlap and
# no background shows through as white lines between them
hx = rx ** 0.52
ylo(y) = ylog ? y / dy ** 1.04 : y - 1.04 * dy
yhi(y) = ylog ? y * dy ** 1.04 : y + 1.04 * dy
# a point is drawn only by the plot for its status: the x coordinate is NaN elsewhere
kx(s) = strcol("status") eq s ? column("k_n_per_m") : NaN
cmd = sprintf("plot f using (kx(\"ok\")):\"%s\":(column(\"k_n_per_m\")/hx):(column(\"k_n_per_m\")*hx):(ylo(column(\"%s\"))):(yhi(column(\"%s\"))):(100*column(\"ripple\")) with boxxyerror fs solid 1.0 noborder lc palette notitle", ycol, ycol, ycol)
do for [i = 1:words(statuses)] {
    s = word(statuses, i)
    stats f using (strcol("status") eq s ? 1 : 0) nooutput
    if (STATS_sum > 0) {
        cmd = cmd . sprintf(", f using (kx(\"%s\")):\"%s\":(column(\"k_n_per_m\")/hx):(column(\"k_n_per_m\")*hx):(ylo(column(\"%s\"))):(yhi(column(\"%s\"))) with boxxyerror fs solid 1.0 noborder lc rgb \"#%06x\" title \"%s\"", s, ycol, ycol, ycol, status_color(s), s)
    }
}
set logscale x
set format x "10^{%L}"
if (ylog) { set logscale y; set format y "10^{%L}" }
eval 'set xrange '.xr
eval 'set yrange '.yr
do for [fmt in "png svg"] {
    if (fmt eq "png") { eval png_term } else { eval svg_term }
    set output out.'.'.fmt
    eval cmd
    unset output
}
