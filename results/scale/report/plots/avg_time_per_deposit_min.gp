# forager report --group-by robots,beacons,perception: Average time per deposit (avg_time_per_deposit_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot avg_time_per_deposit_min.gp
$s0 << EOD
6 6.19458333333 0.625586815567 5
12 17.3618685185 2.84545583738 5
24 61.5337241196 6.75230299946 5
EOD
$s1 << EOD
6 9.50712037037 1.70700675854 5
12 26.1539440236 4.1159786756 5
24 68.8627066979 6.06818915541 4
EOD
$s2 << EOD
6 6.35613888889 0.801596613989 5
12 14.5869409371 1.74948850133 3
24 40.1158862434 0 1
EOD
$s3 << EOD
6 7.81305925926 0.800212458569 5
12 25.3562268519 6.23755918767 3
EOD
$s4 << EOD
6 7.48917592593 1.61035204733 5
12 17.1559642256 0.725945911414 5
24 51.4150132327 8.19261818671 5
EOD
$s5 << EOD
6 8.1756712963 0.234504350451 4
12 31.0550092593 7.03314672414 5
24 72.0791098485 15.2385471266 3
EOD
set title "Average time per deposit against robots (mean and sd over runs)"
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
set output "avg_time_per_deposit_min.png"
plot $s0 using ($1*0.928767346747):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 1 pt 7 title "With HSI, beacons=2, perception=geometric", \
     $s1 using ($1*0.95663036715):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, beacons=2, perception=geometric", \
     $s2 using ($1*0.985329278164):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, beacons=2, perception=rendered", \
     $s3 using ($1*1.01488915651):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 2 pt 5 title "Without HSI, beacons=2, perception=rendered", \
     $s4 using ($1*1.0453358312):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 1 pt 7 title "With HSI, beacons=4, perception=geometric", \
     $s5 using ($1*1.07669590614):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 2 pt 5 title "Without HSI, beacons=4, perception=geometric"
set terminal svg size 800,720 dynamic noenhanced font "Arial,12"
set output "avg_time_per_deposit_min.svg"
replot
unset output
