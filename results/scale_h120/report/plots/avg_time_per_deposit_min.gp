# forager report --group-by robots,beacons,perception,beacon_contacts,operator: Average time per deposit (avg_time_per_deposit_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot avg_time_per_deposit_min.gp
$s1 << EOD
48 77.7345347075 4.36163224098 5
EOD
$s2 << EOD
48 75.4866474359 8.63988449972 5
96 87.9681388889 17.35400084 5
EOD
$s3 << EOD
48 74.2536118034 3.71190799471 5
96 88.9660058081 4.19975229177 5
EOD
$s4 << EOD
48 58.1369959728 6.01635226957 5
96 78.4925491003 4.27038298343 5
EOD
$s5 << EOD
48 73.4301526608 4.32318233847 5
EOD
$s6 << EOD
48 63.6522888844 3.80229491444 5
96 75.1459348708 8.54806392096 5
EOD
$s8 << EOD
48 60.0056189757 4.37735505925 5
96 77.6782222885 3.0248685581 5
EOD
$s10 << EOD
48 66.0680288245 1.8675483901 3
EOD
$s12 << EOD
48 58.5950437334 3.2087348467 5
96 74.4589480452 3.56452898151 5
EOD
$s14 << EOD
48 84.2680555556 4.97913857113 3
EOD
$s16 << EOD
48 69.067699519 7.54841585698 5
96 74.5931666667 21.9116350165 5
EOD
$s17 << EOD
48 73.8349241667 5.40964565475 5
96 88.9997503374 2.26804264972 3
EOD
$s18 << EOD
48 59.5601644282 4.42770748054 5
96 73.1084748538 1.86459809676 5
EOD
set title "Average time per deposit against robots (mean and sd over runs)\nperception=geometric in every line"
set xlabel "robots"
set ylabel "minutes"
set grid
set key below left Left reverse
set bars 1.5
set xtics ("48" 48, "96" 96, "192" 192)
set logscale x 2
set xrange [38.4:240]
set offsets 0, 0, graph 0.05, graph 0.05
set terminal pngcairo size 800,860 noenhanced font ",12"
set output "avg_time_per_deposit_min.png"
plot $s1 using ($1*0.837484256684):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, beacons=0, beacon_contacts=all, operator=none", \
     $s2 using ($1*0.862608784384):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, beacons=2, beacon_contacts=all, operator=scripted", \
     $s3 using ($1*0.888487047916):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 2 pt 5 title "Without HSI, beacons=2, beacon_contacts=all, operator=scripted", \
     $s4 using ($1*0.915141659353):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 1 pt 7 title "With HSI, beacons=2, beacon_contacts=all, operator=scripted:crowd", \
     $s5 using ($1*0.942595909134):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 2 pt 5 title "Without HSI, beacons=2, beacon_contacts=all, operator=scripted:crowd", \
     $s6 using ($1*0.970873786408):2:3 with yerrorlines lw 1.5 lc rgb "#ccbb44" dt 1 pt 7 title "With HSI, beacons=2, beacon_contacts=all, operator=scripted:crowd_lag_share_025", \
     $s8 using ($1*1):2:3 with yerrorlines lw 1.5 lc rgb "#66ccee" dt 1 pt 7 title "With HSI, beacons=2, beacon_contacts=all, operator=scripted:crowd_lag_share_075", \
     $s10 using ($1*1.03):2:3 with yerrorlines lw 1.5 lc rgb "#aa3377" dt 1 pt 7 title "With HSI, beacons=2, beacon_contacts=all, operator=scripted:crowd_one_beacon", \
     $s12 using ($1*1.0609):2:3 with yerrorlines lw 1.5 lc rgb "#bbbbbb" dt 1 pt 7 title "With HSI, beacons=2, beacon_contacts=all, operator=scripted:crowd_share_source", \
     $s14 using ($1*1.092727):2:3 with yerrorlines lw 1.5 lc rgb "#000000" dt 1 pt 7 title "With HSI, beacons=2, beacon_contacts=walls, operator=scripted", \
     $s16 using ($1*1.12550881):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 1 pt 7 title "With HSI, beacons=4, beacon_contacts=all, operator=scripted", \
     $s17 using ($1*1.1592740743):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, beacons=4, beacon_contacts=all, operator=scripted", \
     $s18 using ($1*1.19405229653):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, beacons=4, beacon_contacts=all, operator=scripted:crowd"
set terminal svg size 800,860 dynamic noenhanced font "Arial,12"
set output "avg_time_per_deposit_min.svg"
replot
unset output
