# The distribution of the mean force of the paper's needle (k = 150 N/m,
# b = 0.01 N s/m, at the speed that gives it 30 mN) under mu ~ U(0.45, 0.55)
# and m, r +- 5 % (uniform): a histogram of F_mean over the certified samples
# of `vibroforce uq` (input: uq_needle.csv, the samples; uq_needle_q.dat,
# its quantiles 1, 5, 50, 95, 99 % read from the JSON).
load 'plots/style.gp'
f = dir.'/uq_needle.csv'
out = dir.'/uq_needle_force_hist'
q = dir.'/uq_needle_q.dat'
unset datafile columnheaders
stats q using 1 nooutput
q01 = STATS_min
stats q using 5 nooutput
q99 = STATS_min
stats q using 2 nooutput
q05 = STATS_min
stats q using 3 nooutput
q50 = STATS_min
stats q using 4 nooutput
q95 = STATS_min
set datafile columnheaders
nb = 60
w = (1.2 * q99 - 0.8 * q01) / nb
bin(x) = w * floor(x / w) + 0.5 * w
set title "Needle at 30 mN: mean force under {/Symbol m} ~ U(0.45, 0.55), m, r +-5 %"
set xlabel "mean force F_{mean} (mN)"
set ylabel "samples per bin"
set style fill solid 0.6 border lc rgb '#1f77b4'
set arrow 1 from 1e3 * q05, graph 0 to 1e3 * q05, graph 1 nohead ls 2
set arrow 2 from 1e3 * q50, graph 0 to 1e3 * q50, graph 1 nohead ls 3
set arrow 3 from 1e3 * q95, graph 0 to 1e3 * q95, graph 1 nohead ls 2
set arrow 4 from 1e3 * q01, graph 0 to 1e3 * q01, graph 1 nohead ls 9
set arrow 5 from 1e3 * q99, graph 0 to 1e3 * q99, graph 1 nohead ls 9
set label 1 sprintf("5 %%: %.1f mN", 1e3 * q05) at 1e3 * q05, graph 0.95 right offset -0.5, 0
set label 2 sprintf("median %.1f mN", 1e3 * q50) at 1e3 * q50, graph 0.90 left offset 0.5, 0
set label 3 sprintf("95 %%: %.1f mN", 1e3 * q95) at 1e3 * q95, graph 0.95 left offset 0.5, 0
set key top left
do for [fmt in "png svg"] {
    eval(fmt eq "png" ? png_term : svg_term)
    set output out.'.'.fmt
    plot f using (1e3 * bin(column("force_mean_n"))):(ok(strcol("status"))) smooth freq \
         with boxes lc rgb '#1f77b4' title "certified samples", \
         NaN with lines ls 9 title "1 % and 99 %"
    set output
}
