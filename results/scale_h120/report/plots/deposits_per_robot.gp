# forager report --group-by robots,beacons,perception,beacon_contacts,operator: Deposits per robot (deposits_per_robot) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot deposits_per_robot.gp
$s1 << EOD
48 0.579166666667 0.0451655903931 5
EOD
$s2 << EOD
48 0.154166666667 0.0891218734842 5
96 0.0291666666667 0.00871520860973 5
EOD
$s3 << EOD
48 0.575 0.060020251212 5
96 0.11875 0.0309008270296 5
EOD
$s4 << EOD
48 1.1375 0.0652186493437 5
96 0.283333333333 0.0462340437941 5
EOD
$s5 << EOD
48 0.558333333333 0.0970484558238 5
EOD
$s6 << EOD
48 0.833333333333 0.103119738923 5
96 0.147916666667 0.0307247525078 5
EOD
$s8 << EOD
48 1.12916666667 0.155484234642 5
96 0.302083333333 0.0593841367239 5
EOD
$s10 << EOD
48 0.625 0.0551198189805 3
EOD
$s12 << EOD
48 1.00416666667 0.147608246533 5
96 0.285416666667 0.027163343355 5
EOD
$s14 << EOD
48 0.125 0.0625 3
EOD
$s16 << EOD
48 0.279166666667 0.0828108621431 5
96 0.01875 0.00465847495312 5
EOD
$s17 << EOD
48 0.491666666667 0.0915245109854 5
96 0.149305555556 0.0433680416555 3
EOD
$s18 << EOD
48 0.808333333333 0.14083703151 5
96 0.214583333333 0.0334308469498 5
EOD
set title "Deposits per robot against robots (mean and sd over runs)\nperception=geometric in every line"
set xlabel "robots"
set ylabel "pucks per robot"
set grid
set key below left Left reverse
set bars 1.5
set xtics ("48" 48, "96" 96, "192" 192)
set logscale x 2
set xrange [38.4:240]
set offsets 0, 0, graph 0.05, graph 0.05
set terminal pngcairo size 800,860 noenhanced font ",12"
set output "deposits_per_robot.png"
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
set output "deposits_per_robot.svg"
replot
unset output
