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
set cblabel "ripple (F_{max} - F_{min}) / F_{mean} (%)"
set palette defined (0 "#440154", 1 "#3b528b", 2 "#21918c", 3 "#5ec962", 4 "#fde725")
set key outside right bottom vertical
ylo(y) = ylog ? y / dy : y - dy
yhi(y) = ylog ? y * dy : y + dy
# a point is drawn only by the plot for its status: the x coordinate is NaN elsewhere
kx(s) = strcol("status") eq s ? column("k_n_per_m") : NaN
cmd = sprintf("plot f using (kx(\"ok\")):\"%s\":(column(\"k_n_per_m\")/sqrt(rx)):(column(\"k_n_per_m\")*sqrt(rx)):(ylo(column(\"%s\"))):(yhi(column(\"%s\"))):(100*column(\"ripple\")) with boxxyerror fs solid 1.0 noborder lc palette title \"certified (colour: ripple)\"", ycol, ycol, ycol)
do for [i = 1:words(statuses)] {
    s = word(statuses, i)
    stats f using (strcol("status") eq s ? 1 : 0) nooutput
    if (STATS_sum > 0) {
        cmd = cmd . sprintf(", f using (kx(\"%s\")):\"%s\":(column(\"k_n_per_m\")/sqrt(rx)):(column(\"k_n_per_m\")*sqrt(rx)):(ylo(column(\"%s\"))):(yhi(column(\"%s\"))) with boxxyerror fs solid 1.0 noborder lc rgb \"#%06x\" title \"%s\"", s, ycol, ycol, ycol, status_color(s), s)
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
