# forager report --group-by robots,beacons,perception,beacon_contacts,operator: Active time (active_time_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot active_time_min.gp
$s0 << EOD
6 11.1935777778 0.364233835339 5
EOD
$s1 << EOD
6 0.967194444444 0.487166370484 5
EOD
$s2 << EOD
6 11.8803722222 3.30647293436 5
EOD
$s3 << EOD
6 0.720953703704 0.0265220810249 3
EOD
set title "Active time against robots (mean and sd over runs)\nbeacons=2, perception=geometric, beacon_contacts=all in every line"
set xlabel "robots"
set ylabel "minutes"
set grid
set key below left Left reverse
set bars 1.5
set xtics ("6" 6)
set xrange [5.5:6.5]
set offsets 0, 0, graph 0.05, graph 0.05
set terminal pngcairo size 800,680 noenhanced font ",12"
set output "active_time_min.png"
plot $s0 using ($1+-0.06):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 1 pt 7 title "With HSI, operator=scripted", \
     $s1 using ($1+-0.02):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, operator=scripted", \
     $s2 using ($1+0.02):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, operator=scripted:crowd", \
     $s3 using ($1+0.06):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 2 pt 5 title "Without HSI, operator=scripted:crowd"
set terminal svg size 800,680 dynamic noenhanced font "Arial,12"
set output "active_time_min.svg"
replot
unset output
