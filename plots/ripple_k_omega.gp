# Ripple over stiffness and motor speed at b = 0.01 N s/m (input:
# ripple_k_omega.csv, quantity steady, k = log:10:60000:72,
# omega = lin:975:1258:60).
load 'plots/style.gp'
f = dir.'/ripple_k_omega.csv'
out = dir.'/ripple_k_omega'
ycol = "omega_rad_s"
ylog = 0
rx = (60000.0 / 10.0) ** (1.0 / 71)
dy = 0.5 * (1258.0 - 975.0) / 59
set title "Force ripple over stiffness and motor speed, b = 0.01 N s/m"
set xlabel "manipulator stiffness k (N/m)"
set ylabel "motor speed ω (rad/s)"
xr = sprintf('[%g:%g]', 10 / sqrt(rx), 60000 * sqrt(rx))
yr = sprintf('[%g:%g]', 975 - dy, 1258 + dy)
load 'plots/ripple_map.gp'
