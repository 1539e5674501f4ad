# forager report --group-by robots,perception,sighting: Wandering time (wandering_time_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot wandering_time_min.gp
$s0 << EOD
6 1.79358888889 0.141285876303 5
12 5.39874444444 0.648250526599 5
EOD
$s1 << EOD
6 26.85325 2.43353622315 5
12 65.6041527778 19.8073533084 5
EOD
$s2 << EOD
6 1.82464444444 0.229106100919 5
12 5.73493888889 1.1578030636 5
EOD
$s3 << EOD
6 11.17225 2.15879054216 5
12 47.6424027778 17.1187457105 5
EOD
$s4 << EOD
6 1.82519444444 0.357638781553 5
12 6.038325 0.671760807594 5
EOD
$s5 << EOD
6 22.6483055556 6.75838601044 5
12 48.9995666667 8.34286078663 5
EOD
$s6 << EOD
6 1.79018888889 0.159058047095 5
12 5.75048888889 1.26784814414 5
EOD
$s7 << EOD
6 10.22975 1.13263509264 5
12 46.6455694444 14.9065219978 5
EOD
set title "Wandering time against robots (mean and sd over runs)"
set xlabel "robots"
set ylabel "minutes"
set grid
set key below left Left reverse
set bars 1.5
set xtics ("6" 6, "12" 12)
set xrange [5.52:12.48]
set offsets 0, 0, graph 0.05, graph 0.05
set terminal pngcairo size 800,760 noenhanced font ",12"
set output "wandering_time_min.png"
plot $s0 using ($1+-0.21):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 1 pt 7 title "With HSI, perception=geometric, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s1 using ($1+-0.15):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, perception=geometric, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s2 using ($1+-0.09):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, perception=geometric, sighting=none", \
     $s3 using ($1+-0.03):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 2 pt 5 title "Without HSI, perception=geometric, sighting=none", \
     $s4 using ($1+0.03):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 1 pt 7 title "With HSI, perception=rendered, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s5 using ($1+0.09):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 2 pt 5 title "Without HSI, perception=rendered, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s6 using ($1+0.15):2:3 with yerrorlines lw 1.5 lc rgb "#ccbb44" dt 1 pt 7 title "With HSI, perception=rendered, sighting=none", \
     $s7 using ($1+0.21):2:3 with yerrorlines lw 1.5 lc rgb "#ccbb44" dt 2 pt 5 title "Without HSI, perception=rendered, sighting=none"
set terminal svg size 800,760 dynamic noenhanced font "Arial,12"
set output "wandering_time_min.svg"
replot
unset output
