# Sobol' indices of the needle's mean force and ripple (k = 150 N/m,
# b = 0.01 N s/m, 30 mN) for mu, M, m, r and omega: first-order and total
# indices with their 95 % bootstrap intervals from `vibroforce uq --sobol`
# (input: uq_needle_sobol.dat, one line per output and parameter:
# output,parameter,first,first_lo,first_hi,total,total_lo,total_hi).
load 'plots/style.gp'
f = dir.'/uq_needle_sobol.dat'
out = dir.'/uq_needle_sobol'
set datafile separator comma
unset datafile columnheaders
set title "Needle at 30 mN: Sobol' indices (Saltelli 2010 first order, Jansen total, 95 % bootstrap)"
set ylabel "index"
set yrange [-0.05:1.05]
set style data histograms
set style histogram errorbars gap 2 lw 1.5
set style fill solid 0.7 border -1
set key top right
set xtics rotate by 0
do for [fmt in "png svg"] {
    eval(fmt eq "png" ? png_term : svg_term)
    set output out.'.'.fmt
    set multiplot layout 1,2
    set title "F_{mean}"
    plot f every ::0::4 using 3:4:5:xtic(2) lc rgb '#1f77b4' title "first order", \
         '' every ::0::4 using 6:7:8 lc rgb '#d62728' title "total"
    set title "ripple (heavy-tailed near the onset: wide intervals)"
    set yrange [*:*]
    plot f every ::5::9 using 3:4:5:xtic(2) lc rgb '#1f77b4' title "first order", \
         '' every ::5::9 using 6:7:8 lc rgb '#d62728' title "total"
    unset multiplot
    set output
}
