# Ripple against attachment margin for a 30 mN push: the best design for
# each required margin (input: design_tradeoff.csv, quantity design), with
# the paper's design point (k = 150 N/m, b = 0.01 N s/m) where this model
# gives it 30 mN (paper_omega, paper_margin, paper_ripple from run-paper.sh).
load 'plots/style.gp'
f = dir.'/design_tradeoff.csv'
if (!exists("paper_margin")) paper_margin = 0.99; paper_ripple = 0.0208; paper_omega = 1071.85
okx(s) = strcol("status") eq "ok" ? 1 - column("margin") : NaN
badx(s) = strcol("status") eq "infeasible" ? 1 - column("margin") : NaN
do for [fmt in "png svg"] {
    if (fmt eq "png") { eval png_term } else { eval svg_term }
    set output dir.'/design_tradeoff.'.fmt
    set title "Smallest ripple against required attachment margin, 30 mN ± 1 % (vibroforce design)"
    set xlabel "1 - margin (the design needs k ≤ (1 - margin) k_c)"
    set ylabel "ripple (F_{max} - F_{min}) / F_{mean} (%)"
    set y2label "stiffness (N/m)"
    set logscale x
    set xrange [2 : 5e-5]
    set format x "10^{%L}"
    set logscale y
    set yrange [0.05 : 50]
    set logscale y2
    set y2range [1 : 1e5]
    set ytics nomirror
    set y2tics
    set key left top
    set label 1 sprintf("paper design k = 150 N/m, b = 0.01 N s/m:\nbelow\\_onset at 947 rad/s; at %.1f rad/s\n(30 mN here) ripple %.2f %%", paper_omega, 100 * paper_ripple) \
        at (1 - paper_margin) * 1.6, 100 * paper_ripple * 2.2 front
    set label 2 "red crosses along the bottom: no design meets every constraint at that margin\n(no ripple to show); the label names the constraint that could not be met" at graph 0.02, graph 0.42 front
    plot f using (okx(0)):(100*column("ripple")) with linespoints ls 1 title "best ripple (certified designs)", \
         f using (badx(0)):(0.065):(strcol("violated_constraint")) with labels left rotate by 50 point pt 2 ps 1.5 lc rgb "#d62728" offset 0.3,0.6 notitle, \
         f using (okx(0)):"k_n_per_m" axes x1y2 with linespoints ls 3 dt 2 title "k of that design (right axis)", \
         f using (1 - column("margin")):((1 - column("margin")) * column("k_c_n_per_m")) axes x1y2 with lines ls 9 title "limit (1 - margin) k_c (right axis)", \
         '+' using (1 - paper_margin):(100 * paper_ripple) every ::0::0 with points pt 5 ps 2 lc rgb "black" title "paper design (Fig. 17)"
    unset output
}
