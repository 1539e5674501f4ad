# forager report --group-by robots,beacons,perception: Wandering time (wandering_time_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot wandering_time_min.gp
$s0 << EOD
6 1.76436111111 0.205267556316 5
12 7.87048055556 1.97925957188 5
24 28.6139125 2.70501435758 5
EOD
$s1 << EOD
6 22.4863055556 7.1736312692 5
12 76.5895416667 17.982594975 5
24 200.318597222 29.8187515257 4
EOD
$s2 << EOD
6 1.92801111111 0.283977504787 5
12 5.28906944444 0.807298513233 3
24 16.8201527778 0 1
EOD
$s3 << EOD
6 21.4878611111 7.87773316131 5
12 64.0473287037 15.0921786438 3
EOD
$s4 << EOD
6 2.70441666667 0.97295972464 5
12 6.44145555556 0.354910425118 5
24 24.6030694444 4.96748663297 5
EOD
$s5 << EOD
6 17.4653472222 1.89542778019 4
12 87.2256805556 21.7084702423 5
24 194.552173611 34.5743391279 3
EOD
set title "Wandering time against robots (mean and sd over runs)"
set xlabel "robots"
set ylabel "minutes"
set grid
set key below left Left reverse
set bars 1.5
set xtics ("6" 6, "12" 12, "24" 24, "48" 48)
set logscale x 2
set xrange [4.8:60]
set offsets 0, 0, graph 0.05, graph 0.05
set terminal pngcairo size 800,720 noenhanced font ",12"
set output "wandering_time_min.png"
plot $s0 using ($1*0.928767346747):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 1 pt 7 title "With HSI, beacons=2, perception=geometric", \
     $s1 using ($1*0.95663036715):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, beacons=2, perception=geometric", \
     $s2 using ($1*0.985329278164):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, beacons=2, perception=rendered", \
     $s3 using ($1*1.01488915651):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 2 pt 5 title "Without HSI, beacons=2, perception=rendered", \
     $s4 using ($1*1.0453358312):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 1 pt 7 title "With HSI, beacons=4, perception=geometric", \
     $s5 using ($1*1.07669590614):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 2 pt 5 title "Without HSI, beacons=4, perception=geometric"
set terminal svg size 800,720 dynamic noenhanced font "Arial,12"
set output "wandering_time_min.svg"
replot
unset output
