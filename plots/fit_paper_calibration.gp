# The paper, calibrated (studies/paper_calibration.*, vibroforce fit): k_c
# against speed (top) and the needle's mean force against speed (bottom)
# under the friction law fitted to what the paper reports, against those
# reports. Inputs from studies/run-paper.sh: paper_calibration_kc_TAG.csv and
# paper_calibration_force_TAG.csv (vibroforce sweep under each fitted model:
# TAG mu, mu_lo, mu_hi (mu -+ 2 standard errors scaled by chi2/dof), mu_r)
# and fit_paper_calibration_vars.gp (the fitted values).
load 'plots/style.gp'
vars = dir.'/fit_paper_calibration_vars.gp'
if (!exists("mu_fit")) load vars
kc(t) = dir.'/paper_calibration_kc_'.t.'.csv'
fo(t) = dir.'/paper_calibration_force_'.t.'.csv'
okv(v) = (strcol("status") eq "ok") ? v : NaN
# the paper's reports: omega, value, sd (a header line: style.gp reads one)
$kc_paper << EOD
omega,value,sd
900,980,50
EOD
$f_paper << EOD
omega,value,sd
947,30,3
EOD
$push_paper << EOD
omega,value
800,0
EOD
do for [fmt in "png svg"] {
    if (fmt eq "png") { eval png_term } else { eval svg_term }
    set output dir.'/fit_paper_calibration.'.fmt
    set multiplot layout 2,1 title sprintf("The paper's platform calibrated to its own reports (vibroforce fit): two numbers, thin data")
    set xrange [790:1010]
    set xlabel "motor speed ω (rad/s)"
    set ylabel "k_c (N/m), b = 0.01 N s/m"
    set logscale y
    set key right bottom
    set arrow 1 from 800, graph 0 to 800, graph 1 nohead dt 3 lc rgb "#777777"
    plot kc('mu') using "omega_rad_s":(okv(column("k_c_n_per_m"))) with lines ls 1 \
             title sprintf("one coefficient: μ = %.4f ± %.4f (scaled by χ^2/dof = %.1f)", mu_fit, mu_se_scaled, mu_chi2), \
         kc('mu_lo') using "omega_rad_s":(okv(column("k_c_n_per_m"))) with lines ls 1 lw 1 dt 2 \
             title "μ ± 2 standard errors", \
         kc('mu_hi') using "omega_rad_s":(okv(column("k_c_n_per_m"))) with lines ls 1 lw 1 dt 2 notitle, \
         kc('mu_r') using "omega_rad_s":(okv(column("k_c_n_per_m"))) with lines ls 2 \
             title sprintf("with the eccentricity: μ = %.3f ± %.3f, r = %.3f ± %.3f mm (0 dof)", mur_mu, mur_mu_se, 1e3*mur_r, 1e3*mur_r_se), \
         $kc_paper using 1:2:3 with yerrorbars pt 7 ps 1.2 lc rgb "#000000" title "paper: k_c = 980 N/m at 900 rad/s (Fig. 11)"
    unset logscale y
    set ylabel "mean force (mN), k = 150 N/m, b = 0.01 N s/m"
    set key left top
    plot fo('mu') using "omega_rad_s":(okv(1000*column("force_mean_n"))) with lines ls 1 title "one coefficient", \
         fo('mu_lo') using "omega_rad_s":(okv(1000*column("force_mean_n"))) with lines ls 1 lw 1 dt 2 notitle, \
         fo('mu_hi') using "omega_rad_s":(okv(1000*column("force_mean_n"))) with lines ls 1 lw 1 dt 2 notitle, \
         fo('mu_r') using "omega_rad_s":(okv(1000*column("force_mean_n"))) with lines ls 2 title "with the eccentricity", \
         $f_paper using 1:2:3 with yerrorbars pt 7 ps 1.2 lc rgb "#000000" title "paper: about 30 mN at 947 rad/s (Figs. 15-17)", \
         $push_paper using 1:2 with points pt 6 ps 2 lc rgb "#000000" title "paper: pushes at 800 rad/s (Experiments 1, 2); neither model does"
    unset multiplot
    unset output
    unset arrow 1
}
