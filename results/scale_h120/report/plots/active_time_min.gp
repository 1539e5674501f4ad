# forager report --group-by robots,beacons,perception,beacon_contacts,operator: Active time (active_time_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot active_time_min.gp
$s1 << EOD
48 0.394055555556 0.139805981304 5
EOD
$s2 << EOD
48 82.7701041667 3.72828430132 5
96 73.7918819444 8.07125897155 5
EOD
$s3 << EOD
48 0.586131944444 0.370638702566 5
96 0.144020833333 0.0778807607761 5
EOD
$s4 << EOD
48 71.8297638889 1.74275992963 5
96 48.8065798611 1.1148962081 5
EOD
$s5 << EOD
48 0.358763888889 0.0655889846426 5
EOD
$s6 << EOD
48 87.14025 1.56363979789 5
96 59.4958541667 2.68000313471 5
EOD
$s8 << EOD
48 59.8703125 2.28498060335 5
96 40.8825798611 1.53518846135 5
EOD
$s10 << EOD
48 87.7829166667 3.30878138274 3
EOD
$s12 << EOD
48 70.2490416667 2.40825686997 5
96 47.9157708333 2.72265791467 5
EOD
$s14 << EOD
48 93.2345023148 4.36863166927 3
EOD
$s16 << EOD
48 94.72775 4.03248488422 5
96 101.145350694 2.75930909033 5
EOD
$s17 << EOD
48 0.379277777778 0.0583732058257 5
96 0.132638888889 0.022610946084 3
EOD
$s18 << EOD
48 104.033715278 2.21512078355 5
96 96.6499722222 2.46162847824 5
EOD
set title "Active time against robots (mean and sd over runs)\nperception=geometric in every line"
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
set output "active_time_min.png"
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
set output "active_time_min.svg"
replot
unset output
