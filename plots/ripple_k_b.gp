# Ripple over stiffness and damping at omega = 1100 rad/s (input:
# ripple_k_b.csv, quantity steady, k = log:10:30000:72, b = log:1e-4:20:60).
load 'plots/style.gp'
f = dir.'/ripple_k_b.csv'
out = dir.'/ripple_k_b'
ycol = "b_n_s_per_m"
ylog = 1
rx = (30000.0 / 10.0) ** (1.0 / 71)
dy = sqrt((20.0 / 1e-4) ** (1.0 / 59))
set title "Force ripple over stiffness and damping, ω = 1100 rad/s"
set xlabel "manipulator stiffness k (N/m)"
set ylabel "manipulator damping b (N s/m)"
xr = sprintf('[%g:%g]', 10 / sqrt(rx), 30000 * sqrt(rx))
yr = sprintf('[%g:%g]', 1e-4 / dy, 20 * dy)
load 'plots/ripple_map.gp'
