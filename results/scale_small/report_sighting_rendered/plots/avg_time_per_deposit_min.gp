# forager report --group-by robots,perception,sighting: Average time per deposit (avg_time_per_deposit_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot avg_time_per_deposit_min.gp
$s0 << EOD
6 5.838 0.0962875007112 5
12 15.9208863636 1.22020208341 5
EOD
$s1 << EOD
6 9.93673888889 1.64887809345 5
12 23.9314701178 0.860456714566 5
EOD
$s2 << EOD
6 5.99595 0.153925012557 5
12 15.8687968013 1.70930044327 5
EOD
$s3 << EOD
6 5.19186851852 1.07308040727 5
12 18.164662037 4.41637262713 5
EOD
$s4 << EOD
6 5.87375 0.653508043061 5
12 16.4664490741 1.23659449673 5
EOD
$s5 << EOD
6 10.0644444444 2.48286094384 5
12 20.5474814815 3.6353024137 5
EOD
$s6 << EOD
6 5.72318518519 0.581571087399 5
12 16.0471616162 2.29756793155 5
EOD
$s7 << EOD
6 4.75454259259 0.694592276814 5
12 15.6091481481 1.53588486546 5
EOD
set title "Average time per deposit against robots (mean and sd over runs)"
set xlabel "robots"
set ylabel "minutes"
set grid
set key below left Left reverse
set bars 1.5
set xtics ("6" 6, "12" 12)
set xrange [5.52:12.48]
set offsets 0, 0, graph 0.05, graph 0.05
set terminal pngcairo size 800,760 noenhanced font ",12"
set output "avg_time_per_deposit_min.png"
plot $s0 using ($1+-0.21):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 1 pt 7 title "With HSI, perception=geometric, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s1 using ($1+-0.15):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, perception=geometric, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s2 using ($1+-0.09):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, perception=geometric, sighting=none", \
     $s3 using ($1+-0.03):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 2 pt 5 title "Without HSI, perception=geometric, sighting=none", \
     $s4 using ($1+0.03):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 1 pt 7 title "With HSI, perception=rendered, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s5 using ($1+0.09):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 2 pt 5 title "Without HSI, perception=rendered, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s6 using ($1+0.15):2:3 with yerrorlines lw 1.5 lc rgb "#ccbb44" dt 1 pt 7 title "With HSI, perception=rendered, sighting=none", \
     $s7 using ($1+0.21):2:3 with yerrorlines lw 1.5 lc rgb "#ccbb44" dt 2 pt 5 title "Without HSI, perception=rendered, sighting=none"
set terminal svg size 800,760 dynamic noenhanced font "Arial,12"
set output "avg_time_per_deposit_min.svg"
replot
unset output
