# forager report --group-by robots,beacons,perception: Total time (total_time_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot total_time_min.gp
$s0 << EOD
6 13.1791666667 1.18775266318 5
12 47.1878333333 7.72870628458 5
24 176.9095 12.9573574981 5
EOD
$s1 << EOD
6 23.4308333333 7.09804243358 5
12 77.5635 18.0142652192 5
24 202.036416667 30.2503611357 4
EOD
$s2 << EOD
6 13.7135 1.80743679773 5
12 34.7646111111 4.3422527862 3
24 132.360166667 0 1
EOD
$s3 << EOD
6 22.2071666667 7.84516600986 5
12 65.1251666667 14.7259179114 3
EOD
$s4 << EOD
6 18.3611666667 4.32444835917 5
12 40.2741666667 2.96214135194 5
24 144.022833333 27.7641125176 5
EOD
$s5 << EOD
6 18.2105833333 1.88269722542 4
12 88.2021666667 21.5737299549 5
24 196.790166667 35.6617568661 3
EOD
set title "Total time against robots (mean and sd over runs)"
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
set output "total_time_min.png"
plot $s0 using ($1*0.928767346747):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 1 pt 7 title "With HSI, beacons=2, perception=geometric", \
     $s1 using ($1*0.95663036715):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, beacons=2, perception=geometric", \
     $s2 using ($1*0.985329278164):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, beacons=2, perception=rendered", \
     $s3 using ($1*1.01488915651):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 2 pt 5 title "Without HSI, beacons=2, perception=rendered", \
     $s4 using ($1*1.0453358312):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 1 pt 7 title "With HSI, beacons=4, perception=geometric", \
     $s5 using ($1*1.07669590614):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 2 pt 5 title "Without HSI, beacons=4, perception=geometric"
set terminal svg size 800,720 dynamic noenhanced font "Arial,12"
set output "total_time_min.svg"
replot
unset output
