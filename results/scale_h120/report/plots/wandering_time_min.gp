# forager report --group-by robots,beacons,perception: Wandering time (wandering_time_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot wandering_time_min.gp
$s0 << EOD
48 37.2298958333 3.72828430132 5
EOD
$s1 << EOD
48 119.413868056 0.370638702566 5
EOD
$s2 << EOD
48 23.8081597222 3.39542218952 3
EOD
$s3 << EOD
48 119.658599537 0.0243963169819 3
EOD
set title "Wandering time against robots (mean and sd over runs)"
set xlabel "robots"
set ylabel "minutes"
set grid
set key top left
set bars 1.5
set xtics ("48" 48)
set xrange [47.5:48.5]
set offsets 0, 0, graph 0.05, graph 0.05
set terminal pngcairo size 800,600 enhanced font ",12"
set output "wandering_time_min.png"
plot $s0 using ($1+-0.06):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 1 pt 7 title "With HSI, beacons=2, perception=geometric", \
     $s1 using ($1+-0.02):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, beacons=2, perception=geometric", \
     $s2 using ($1+0.02):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, beacons=4, perception=geometric", \
     $s3 using ($1+0.06):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 2 pt 5 title "Without HSI, beacons=4, perception=geometric"
set terminal svg size 800,600 dynamic enhanced font "Arial,12"
set output "wandering_time_min.svg"
replot
unset output
