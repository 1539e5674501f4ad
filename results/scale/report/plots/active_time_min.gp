# forager report --group-by robots,beacons,perception: Active time (active_time_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot active_time_min.gp
$s0 << EOD
6 11.4148055556 1.00993689125 5
12 39.3173527778 5.81250574485 5
24 148.2955875 10.5543831758 5
EOD
$s1 << EOD
6 0.944527777778 0.620083389952 5
12 0.973958333333 0.382366895161 5
24 1.71781944444 0.461582919391 4
EOD
$s2 << EOD
6 11.7854888889 1.56775483961 5
12 29.4755416667 3.53498366341 3
24 115.540013889 0 1
EOD
$s3 << EOD
6 0.719305555556 0.0933082390207 5
12 1.07783796296 0.483886623235 3
EOD
$s4 << EOD
6 15.65675 3.36595804573 5
12 33.8327111111 2.71989055985 5
24 119.419763889 22.9647569132 5
EOD
$s5 << EOD
6 0.745236111111 0.103623491217 4
12 0.976486111111 0.298487322533 5
24 2.23799305556 1.14712940799 3
EOD
set title "Active time against robots (mean and sd over runs)"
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
set output "active_time_min.png"
plot $s0 using ($1*0.928767346747):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 1 pt 7 title "With HSI, beacons=2, perception=geometric", \
     $s1 using ($1*0.95663036715):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, beacons=2, perception=geometric", \
     $s2 using ($1*0.985329278164):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, beacons=2, perception=rendered", \
     $s3 using ($1*1.01488915651):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 2 pt 5 title "Without HSI, beacons=2, perception=rendered", \
     $s4 using ($1*1.0453358312):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 1 pt 7 title "With HSI, beacons=4, perception=geometric", \
     $s5 using ($1*1.07669590614):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 2 pt 5 title "Without HSI, beacons=4, perception=geometric"
set terminal svg size 800,720 dynamic noenhanced font "Arial,12"
set output "active_time_min.svg"
replot
unset output
