# forager report --group-by robots,sighting: Total time (total_time_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot total_time_min.gp
$s0 << EOD
6 12.9871666667 0.376313256034 5
12 35.3728333333 4.62163700555 5
24 160.996277778 24.1084204592 3
EOD
$s1 << EOD
6 27.7141666667 2.06059713568 5
12 66.4031666667 19.7658085958 5
24 170.83225 40.5824695636 4
EOD
$s2 << EOD
6 13.8195 1.51065548687 5
12 45.9548333333 12.1304431883 5
EOD
$s3 << EOD
6 20.5688333333 4.98972338356 5
12 70.9511666667 18.4978305635 5
EOD
$s4 << EOD
6 14.0941666667 1.02782307708 5
12 37.4591666667 7.3196909657 5
24 135.7185 22.9459116426 4
EOD
$s5 << EOD
6 12.1581666667 2.2031355181 5
12 48.7095 17.1918466867 5
24 134.695166667 19.3257232867 5
EOD
set title "Total time against robots (mean and sd over runs)"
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
set output "total_time_min.png"
plot $s0 using ($1*0.928767346747):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 1 pt 7 title "With HSI, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s1 using ($1*0.95663036715):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s2 using ($1*0.985329278164):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, sighting=nest_marker 2.25, source_marker 2.25, beacon_*_marker 2.625", \
     $s3 using ($1*1.01488915651):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 2 pt 5 title "Without HSI, sighting=nest_marker 2.25, source_marker 2.25, beacon_*_marker 2.625", \
     $s4 using ($1*1.0453358312):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 1 pt 7 title "With HSI, sighting=none", \
     $s5 using ($1*1.07669590614):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 2 pt 5 title "Without HSI, sighting=none"
set terminal svg size 800,720 dynamic noenhanced font "Arial,12"
set output "total_time_min.svg"
replot
unset output
