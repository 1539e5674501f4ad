# forager report --group-by robots,sighting: Wandering time (wandering_time_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot wandering_time_min.gp
$s0 << EOD
6 1.79358888889 0.141285876303 5
12 5.39874444444 0.648250526599 5
24 25.883349537 2.23307417042 3
EOD
$s1 << EOD
6 26.85325 2.43353622315 5
12 65.6041527778 19.8073533084 5
24 169.205229167 40.6756725961 4
EOD
$s2 << EOD
6 1.9659 0.227965147021 5
12 7.24443055556 2.07920179246 5
EOD
$s3 << EOD
6 19.4099166667 5.28563901889 5
12 69.9129583333 18.4028266573 5
EOD
$s4 << EOD
6 1.82464444444 0.229106100919 5
12 5.73493888889 1.1578030636 5
24 20.5029357639 4.22236091228 4
EOD
$s5 << EOD
6 11.17225 2.15879054216 5
12 47.6424027778 17.1187457105 5
24 132.8835625 19.5148103258 5
EOD
set title "Wandering time against robots (mean and sd over runs)"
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
set output "wandering_time_min.png"
plot $s0 using ($1*0.928767346747):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 1 pt 7 title "With HSI, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s1 using ($1*0.95663036715):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s2 using ($1*0.985329278164):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, sighting=nest_marker 2.25, source_marker 2.25, beacon_*_marker 2.625", \
     $s3 using ($1*1.01488915651):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 2 pt 5 title "Without HSI, sighting=nest_marker 2.25, source_marker 2.25, beacon_*_marker 2.625", \
     $s4 using ($1*1.0453358312):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 1 pt 7 title "With HSI, sighting=none", \
     $s5 using ($1*1.07669590614):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 2 pt 5 title "Without HSI, sighting=none"
set terminal svg size 800,720 dynamic noenhanced font "Arial,12"
set output "wandering_time_min.svg"
replot
unset output
