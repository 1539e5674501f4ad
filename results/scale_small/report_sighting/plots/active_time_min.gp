# forager report --group-by robots,sighting: Active time (active_time_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot active_time_min.gp
$s0 << EOD
6 11.1935777778 0.364233835339 5
12 29.9740888889 3.99188744227 5
24 135.112928241 22.7601028713 3
EOD
$s1 << EOD
6 0.860916666667 0.563304719304 5
12 0.799013888889 0.21300635025 5
24 1.62702083333 0.322290965887 4
EOD
$s2 << EOD
6 11.8536 1.28958272282 5
12 38.7104027778 10.0752379148 5
EOD
$s3 << EOD
6 1.15891666667 0.686220948248 5
12 1.03820833333 0.214401936993 5
EOD
$s4 << EOD
6 12.2695222222 0.839281912486 5
12 31.7242277778 6.18446079185 5
24 115.215564236 18.8341274296 4
EOD
$s5 << EOD
6 0.985916666667 0.116926034444 5
12 1.06709722222 0.161096652847 5
24 1.81160416667 0.402256945943 5
EOD
set title "Active time against robots (mean and sd over runs)"
set xlabel "robots"
set ylabel "minutes"
set grid
set key below left Left reverse
set bars 1.5
set xtics ("6" 6, "12" 12, "24" 24)
set logscale x 2
set xrange [4.8:30]
set offsets 0, 0, graph 0.05, graph 0.05
set terminal pngcairo size 800,720 noenhanced font ",12"
set output "active_time_min.png"
plot $s0 using ($1*0.928767346747):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 1 pt 7 title "With HSI, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s1 using ($1*0.95663036715):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s2 using ($1*0.985329278164):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, sighting=nest_marker 2.25, source_marker 2.25, beacon_*_marker 2.625", \
     $s3 using ($1*1.01488915651):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 2 pt 5 title "Without HSI, sighting=nest_marker 2.25, source_marker 2.25, beacon_*_marker 2.625", \
     $s4 using ($1*1.0453358312):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 1 pt 7 title "With HSI, sighting=none", \
     $s5 using ($1*1.07669590614):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 2 pt 5 title "Without HSI, sighting=none"
set terminal svg size 800,720 dynamic noenhanced font "Arial,12"
set output "active_time_min.svg"
replot
unset output
