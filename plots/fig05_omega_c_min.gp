# Fig. 5: omega_c_min (eq 7) versus the object mass, with the onset of net
# locomotion and lift-off (input: fig05_omega_c_min.csv, quantity onset).
load 'plots/style.gp'
f = dir.'/fig05_omega_c_min.csv'
do for [fmt in "png svg"] {
    if (fmt eq "png") { eval png_term } else { eval svg_term }
    set output dir.'/fig05_omega_c_min.'.fmt
    set title "Fig. 5: speed needed to move an object of mass M_O carried by the platform (Table I)"
    set xlabel "object mass M_O (g)"
    set ylabel "motor speed ω (rad/s)"
    # the legend in the empty corner below the curves, clear of the labels
    set key right bottom
    set yrange [780:1300]
    set label 1 "no net locomotion: forward and reverse slips cancel" at graph 0.3, graph 0.42 front
    set label 2 "above lift-off the platform hops (normal reaction < 0)" at graph 0.3, first 1280 front
    plot f using (1000*column("object_mass_kg")):"omega_c_min_rad_s":"omega_onset_rad_s" \
            with filledcurves lc rgb "#fde2e4" title "", \
         f using (1000*column("object_mass_kg")):"omega_c_min_rad_s" with lines ls 1 \
            title "ω_{c,min}, eq 7: friction first broken", \
         f using (1000*column("object_mass_kg")):"omega_onset_rad_s" with lines ls 2 \
            title "ω_{onset}: net locomotion begins", \
         f using (1000*column("object_mass_kg")):"omega_liftoff_rad_s" with lines ls 9 \
            title "ω_{liftoff}"
    unset output
}
