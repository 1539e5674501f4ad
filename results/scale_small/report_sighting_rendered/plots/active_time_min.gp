# forager report --group-by robots,perception,sighting: Active time (active_time_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot active_time_min.gp
$s0 << EOD
6 11.1935777778 0.364233835339 5
12 29.9740888889 3.99188744227 5
EOD
$s1 << EOD
6 0.860916666667 0.563304719304 5
12 0.799013888889 0.21300635025 5
EOD
$s2 << EOD
6 12.2695222222 0.839281912486 5
12 31.7242277778 6.18446079185 5
EOD
$s3 << EOD
6 0.985916666667 0.116926034444 5
12 1.06709722222 0.161096652847 5
EOD
$s4 << EOD
6 11.6113055556 1.95186364836 5
12 32.1465083333 1.50699394083 5
EOD
$s5 << EOD
6 0.832194444444 0.355891139376 5
12 1.0876 0.413562244613 5
EOD
$s6 << EOD
6 11.8239777778 1.27383755445 5
12 33.3170111111 6.86928249949 5
EOD
$s7 << EOD
6 0.981416666667 0.161872959256 5
12 1.45426388889 0.745803703115 5
EOD
set title "Active time against robots (mean and sd over runs)"
set xlabel "robots"
set ylabel "minutes"
set grid
set key below left Left reverse
set bars 1.5
set xtics ("6" 6, "12" 12)
set xrange [5.52:12.48]
set offsets 0, 0, graph 0.05, graph 0.05
set terminal pngcairo size 800,760 noenhanced font ",12"
set output "active_time_min.png"
plot $s0 using ($1+-0.21):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 1 pt 7 title "With HSI, perception=geometric, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s1 using ($1+-0.15):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, perception=geometric, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s2 using ($1+-0.09):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, perception=geometric, sighting=none", \
     $s3 using ($1+-0.03):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 2 pt 5 title "Without HSI, perception=geometric, sighting=none", \
     $s4 using ($1+0.03):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 1 pt 7 title "With HSI, perception=rendered, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s5 using ($1+0.09):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 2 pt 5 title "Without HSI, perception=rendered, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s6 using ($1+0.15):2:3 with yerrorlines lw 1.5 lc rgb "#ccbb44" dt 1 pt 7 title "With HSI, perception=rendered, sighting=none", \
     $s7 using ($1+0.21):2:3 with yerrorlines lw 1.5 lc rgb "#ccbb44" dt 2 pt 5 title "Without HSI, perception=rendered, sighting=none"
set terminal svg size 800,760 dynamic noenhanced font "Arial,12"
set output "active_time_min.svg"
replot
unset output
