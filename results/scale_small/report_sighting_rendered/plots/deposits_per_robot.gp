# forager report --group-by robots,perception,sighting: Deposits per robot (deposits_per_robot) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot deposits_per_robot.gp
$s0 << EOD
6 1.66666666667 0 5
12 1.66666666667 0 5
EOD
$s1 << EOD
6 1.66666666667 0 5
12 1.66666666667 0 5
EOD
$s2 << EOD
6 1.66666666667 0 5
12 1.66666666667 0 5
EOD
$s3 << EOD
6 1.66666666667 0 5
12 1.66666666667 0 5
EOD
$s4 << EOD
6 1.66666666667 0 5
12 1.66666666667 0 5
EOD
$s5 << EOD
6 1.66666666667 0 5
12 1.66666666667 0 5
EOD
$s6 << EOD
6 1.66666666667 0 5
12 1.66666666667 0 5
EOD
$s7 << EOD
6 1.66666666667 0 5
12 1.66666666667 0 5
EOD
set title "Deposits per robot against robots (mean and sd over runs)"
set xlabel "robots"
set ylabel "pucks per robot"
set grid
set key below left Left reverse
set bars 1.5
set xtics ("6" 6, "12" 12)
set xrange [5.52:12.48]
set offsets 0, 0, graph 0.05, graph 0.05
set terminal pngcairo size 800,760 noenhanced font ",12"
set output "deposits_per_robot.png"
plot $s0 using ($1+-0.21):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 1 pt 7 title "With HSI, perception=geometric, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s1 using ($1+-0.15):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, perception=geometric, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s2 using ($1+-0.09):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, perception=geometric, sighting=none", \
     $s3 using ($1+-0.03):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 2 pt 5 title "Without HSI, perception=geometric, sighting=none", \
     $s4 using ($1+0.03):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 1 pt 7 title "With HSI, perception=rendered, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s5 using ($1+0.09):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 2 pt 5 title "Without HSI, perception=rendered, sighting=nest_marker 1.5, source_marker 1.5, beacon_*_marker 1.75", \
     $s6 using ($1+0.15):2:3 with yerrorlines lw 1.5 lc rgb "#ccbb44" dt 1 pt 7 title "With HSI, perception=rendered, sighting=none", \
     $s7 using ($1+0.21):2:3 with yerrorlines lw 1.5 lc rgb "#ccbb44" dt 2 pt 5 title "Without HSI, perception=rendered, sighting=none"
set terminal svg size 800,760 dynamic noenhanced font "Arial,12"
set output "deposits_per_robot.svg"
replot
unset output
