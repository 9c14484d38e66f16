# The planar platform (docs/model.md section 13): speed and turning rate
# over the speeds of motors D and E, opposite and same senses, mu forward
# 0.4 and backward 0.6. Inputs: planar_map_opposite.csv, planar_map_same.csv
# (studies/run-paper.sh); points without status ok are left blank.
load 'plots/style.gp'
set terminal pngcairo size 1400,1100 font ",11"
set output dir.'/planar_maps.png'
set multiplot layout 2,2 title "planar platform, {/Symbol m}_{forward} 0.4, {/Symbol m}_{backward} 0.6"
set view map
set size ratio -1
set xlabel "{/Symbol w}_D (rad/s)"
set ylabel "{/Symbol w}_E (rad/s)"
set xrange [837.5:1162.5]
set yrange [837.5:1162.5]
okv(c) = strcol("status") eq "ok" ? column(c) : NaN
unset key
set palette defined (0 "#f7fbff", 1 "#08306b")
set cbrange [*:*]
do for [s in "opposite same"] {
    f = dir.'/planar_map_'.s.'.csv'
    set title "speed (mm/s), ".s." senses (blank: status not ok)"
    set palette defined (0 "#f7fbff", 1 "#08306b")
    plot f using (column("omega_d_rad_s")):(column("omega_e_rad_s")):(okv("speed_mm_s")) with image notitle
    set title "turning rate (deg/s), ".s." senses"
    # white at 0: a range symmetric about it
    stats [*:*][*:*] f using (column("omega_d_rad_s")):(abs(okv("turn_rate_deg_s"))) nooutput
    tmax = STATS_max_y > 0 ? STATS_max_y : 1
    set cbrange [-tmax:tmax]
    set palette defined (-1 "#b2182b", 0 "#f7f7f7", 1 "#2166ac")
    plot f using (column("omega_d_rad_s")):(column("omega_e_rad_s")):(okv("turn_rate_deg_s")) with image notitle
    set cbrange [*:*]
}
unset multiplot
set terminal svg size 1400,1100 font ",11"
set output dir.'/planar_maps.svg'
replot
