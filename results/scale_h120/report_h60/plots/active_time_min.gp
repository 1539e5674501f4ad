# forager report --group-by robots,beacons,perception,beacon_contacts: Active time (active_time_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot active_time_min.gp
$s0 << EOD
48 48.6682847222 3.65062413256 5
96 46.1278819444 2.92243468453 5
192 29.7683420139 0 1
EOD
$s1 << EOD
48 0.189236111111 0.142021796676 5
96 0.0606180555556 0.035350536112 5
192 0.00360243055556 0 1
EOD
$s2 << EOD
48 49.5483796296 2.85243564328 3
EOD
$s4 << EOD
48 47.8952638889 1.86883481536 5
96 53.4203125 0.549094516335 3
EOD
$s5 << EOD
48 0.156152777778 0.045425873228 5
96 0.0521238425926 0.0132741599327 3
EOD
set title "Active time against robots (mean and sd over runs)"
set xlabel "robots"
set ylabel "minutes"
set grid
set key top left
set bars 1.5
set xtics ("48" 48, "96" 96, "192" 192)
set logscale x 2
set xrange [38.4:240]
set offsets 0, 0, graph 0.05, graph 0.05
set terminal pngcairo size 800,600 noenhanced font ",12"
set output "active_time_min.png"
plot $s0 using ($1*0.942595909134):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 1 pt 7 title "With HSI, beacons=2, perception=geometric, beacon_contacts=all", \
     $s1 using ($1*0.970873786408):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, beacons=2, perception=geometric, beacon_contacts=all", \
     $s2 using ($1*1):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, beacons=2, perception=geometric, beacon_contacts=walls", \
     $s4 using ($1*1.03):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 1 pt 7 title "With HSI, beacons=4, perception=geometric, beacon_contacts=all", \
     $s5 using ($1*1.0609):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 2 pt 5 title "Without HSI, beacons=4, perception=geometric, beacon_contacts=all"
set terminal svg size 800,600 dynamic noenhanced font "Arial,12"
set output "active_time_min.svg"
replot
unset output
