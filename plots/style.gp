# style.gp - what every vibroforce figure shares. Each figure script is run
# from the repository root as  gnuplot -e "dir='OUT'" plots/NAME.gp  and
# reads OUT/NAME.csv (written by vibroforce), writing OUT/NAME.png and .svg.
# UTF-8 text (the SVGs must be valid XML: no {/Symbol \ooo} bytes)
set encoding utf8
set datafile separator comma
set datafile columnheaders
set datafile missing "nan"
set grid lw 0.6 lc rgb "#d0d0d0"
set border lw 1.2
set key opaque box lc rgb "#bbbbbb"
set style line 1 lc rgb '#1f77b4' lw 2.5 pt 7 ps 0.8
set style line 2 lc rgb '#d62728' lw 2.5 pt 7 ps 0.8
set style line 3 lc rgb '#2ca02c' lw 2.5 pt 7 ps 0.8
set style line 4 lc rgb '#9467bd' lw 2.5 pt 7 ps 0.8
set style line 5 lc rgb '#ff7f0e' lw 2.5 pt 7 ps 0.8
set style line 9 lc rgb '#555555' lw 1.5 dt 2
ok(s) = (s eq "ok") ? 1 : 0
# the status colours of the maps (non-certified points)
status_color(s) = s eq "detaches" ? 0x9e9e9e : s eq "no_stick" ? 0xf4a261 : \
    s eq "below_onset" ? 0x264653 : s eq "not_converged" ? 0x000000 : \
    s eq "phase_order" ? 0x7b2cbf : s eq "no_reverse_slip" ? 0x8d5524 : 0xe9c46a
if (!exists("dir")) dir = "out/paper"
# set_term(fmt): pngcairo or svg, 1200 x 800
png_term = 'set terminal pngcairo size 1200,800 font "Sans,14" enhanced'
svg_term = 'set terminal svg size 1200,800 font "Sans,14" enhanced dynamic background "#ffffff"'
