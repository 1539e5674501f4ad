# forager report --group-by robots,perception,sighting: Total time (total_time_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot total_time_min.gp
$s0 << EOD
6 12.9871666667 0.376313256034 5
12 35.3728333333 4.62163700555 5
EOD
$s1 << EOD
6 27.7141666667 2.06059713568 5
12 66.4031666667 19.7658085958 5
EOD
$s2 << EOD
6 14.0941666667 1.02782307708 5
12 37.4591666667 7.3196909657 5
EOD
$s3 << EOD
6 12.1581666667 2.2031355181 5
12 48.7095 17.1918466867 5
EOD
$s4 << EOD
6 13.4365 2.30676974722 5
12 38.1848333333 1.70080756962 5
EOD
$s5 << EOD
6 23.4805 6.65154278261 5
12 50.0871666667 8.42786255359 5
EOD
$s6 << EOD
6 13.6141666667 1.39311381843 5
12 39.0675 8.12867409237 5
EOD
$s7 << EOD
6 11.2111666667 1.11291758705 5
12 48.0998333333 15.1912774406 5
EOD
set title "Total time against robots (mean and sd over runs)"
set xlabel "robots"
set ylabel "minutes"
set grid
set key below left Left reverse
set bars 1.5
set xtics ("6" 6, "12" 12)
set xrange [5.52:12.48]
set offsets 0, 0, graph 0.05, graph 0.05
set terminal pngcairo size 800,760 noenhanced font ",12"
set output "total_time_min.png"
plot $s0 using ($1+-0.21):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 1 pt 7 title "With HSI, perception=geometric, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s1 using ($1+-0.15):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, perception=geometric, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s2 using ($1+-0.09):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, perception=geometric, sighting=none", \
     $s3 using ($1+-0.03):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 2 pt 5 title "Without HSI, perception=geometric, sighting=none", \
     $s4 using ($1+0.03):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 1 pt 7 title "With HSI, perception=rendered, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s5 using ($1+0.09):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 2 pt 5 title "Without HSI, perception=rendered, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s6 using ($1+0.15):2:3 with yerrorlines lw 1.5 lc rgb "#ccbb44" dt 1 pt 7 title "With HSI, perception=rendered, sighting=none", \
     $s7 using ($1+0.21):2:3 with yerrorlines lw 1.5 lc rgb "#ccbb44" dt 2 pt 5 title "Without HSI, perception=rendered, sighting=none"
set terminal svg size 800,760 dynamic noenhanced font "Arial,12"
set output "total_time_min.svg"
replot
unset output
