# forager report --group-by robots,beacons,perception: Active time (active_time_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot active_time_min.gp
$s0 << EOD
48 48.6682847222 3.65062413256 5
96 45.5763136574 3.53837693732 3
192 29.7683420139 0 1
EOD
$s1 << EOD
48 0.189236111111 0.142021796676 5
96 0.0464409722222 0.0113840844583 3
192 0.00360243055556 0 1
EOD
$s2 << EOD
48 47.8952638889 1.86883481536 5
EOD
$s3 << EOD
48 0.156152777778 0.045425873228 5
EOD
set title "Active time against robots (mean and sd over runs)"
set xlabel "robots"
set ylabel "minutes"
set grid
set key top left
set bars 1.5
set xtics ("48" 48, "96" 96, "192" 192)
set logscale x 2
set xrange [38.4:240]
set offsets 0, 0, graph 0.05, graph 0.05
set terminal pngcairo size 800,600 enhanced font ",12"
set output "active_time_min.png"
plot $s0 using ($1*0.95663036715):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 1 pt 7 title "With HSI, beacons=2, perception=geometric", \
     $s1 using ($1*0.985329278164):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, beacons=2, perception=geometric", \
     $s2 using ($1*1.01488915651):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, beacons=4, perception=geometric", \
     $s3 using ($1*1.0453358312):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 2 pt 5 title "Without HSI, beacons=4, perception=geometric"
set terminal svg size 800,600 dynamic enhanced font "Arial,12"
set output "active_time_min.svg"
replot
unset output
