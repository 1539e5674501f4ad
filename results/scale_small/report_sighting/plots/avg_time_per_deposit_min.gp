# forager report --group-by robots,sighting: Average time per deposit (avg_time_per_deposit_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot avg_time_per_deposit_min.gp
$s0 << EOD
6 5.838 0.0962875007112 5
12 15.9208863636 1.22020208341 5
24 55.2737674663 5.23408694994 3
EOD
$s1 << EOD
6 9.93673888889 1.64887809345 5
12 23.9314701178 0.860456714566 5
24 58.9177747585 8.96643811577 4
EOD
$s2 << EOD
6 6.18838888889 0.734950228484 5
12 18.7671740741 3.13242664543 5
EOD
$s3 << EOD
6 6.77495555556 1.11159072182 5
12 21.7257142256 2.32139146705 5
EOD
$s4 << EOD
6 5.99595 0.153925012557 5
12 15.8687968013 1.70930044327 5
24 54.3760387062 6.61996007221 4
EOD
$s5 << EOD
6 5.19186851852 1.07308040727 5
12 18.164662037 4.41637262713 5
24 45.159031401 3.96927076848 5
EOD
set title "Average time per deposit against robots (mean and sd over runs)"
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
set output "avg_time_per_deposit_min.png"
plot $s0 using ($1*0.928767346747):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 1 pt 7 title "With HSI, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s1 using ($1*0.95663036715):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s2 using ($1*0.985329278164):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, sighting=nest_marker 2.25, source_marker 2.25, beacon_*_marker 2.625", \
     $s3 using ($1*1.01488915651):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 2 pt 5 title "Without HSI, sighting=nest_marker 2.25, source_marker 2.25, beacon_*_marker 2.625", \
     $s4 using ($1*1.0453358312):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 1 pt 7 title "With HSI, sighting=none", \
     $s5 using ($1*1.07669590614):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 2 pt 5 title "Without HSI, sighting=none"
set terminal svg size 800,720 dynamic noenhanced font "Arial,12"
set output "avg_time_per_deposit_min.svg"
replot
unset output
