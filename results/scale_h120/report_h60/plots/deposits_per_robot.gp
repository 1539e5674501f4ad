# forager report --group-by robots,beacons,perception,beacon_contacts,operator: Deposits per robot (deposits_per_robot) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot deposits_per_robot.gp
$s1 << EOD
48 0.158333333333 0.0456435464588 5
EOD
$s2 << EOD
48 0.05 0.0315953143502 5
96 0.00625 0.00570544330735 5
192 0 0 1
EOD
$s3 << EOD
48 0.1875 0.0416666666667 5
96 0.0125 0.00465847495312 5
192 0 0 6
EOD
$s4 << EOD
48 0.458333333333 0.076546554462 5
96 0.0770833333333 0.0118768273448 5
192 0.00625 0.00570544330735 5
EOD
$s5 << EOD
48 0.183333333333 0.0426956281915 5
192 0 0 5
EOD
$s6 << EOD
48 0.3125 0.0416666666667 5
96 0.0520833333333 0.0208333333333 5
EOD
$s8 << EOD
48 0.479166666667 0.0793309698527 5
96 0.0770833333333 0.0261456258292 5
EOD
$s10 << EOD
48 0.222222222222 0.0731642621726 3
EOD
$s12 << EOD
48 0.429166666667 0.07453559925 5
96 0.075 0.0279508497187 5
EOD
$s14 << EOD
48 0.0208333333333 0.0208333333333 3
EOD
$s16 << EOD
48 0.0875 0.0400737167951 5
96 0.00416666666667 0.00570544330735 5
EOD
$s17 << EOD
48 0.175 0.0432009194861 5
96 0.00694444444444 0.00601406530406 3
EOD
$s18 << EOD
48 0.35 0.0851367364238 5
96 0.0729166666667 0.0164701961467 5
192 0.00104166666667 0.00232923747656 5
EOD
$s19 << EOD
192 0 0 5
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
set terminal pngcairo size 800,880 noenhanced font ",12"
set output "deposits_per_robot.png"
plot $s1 using ($1*0.825197758112):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, beacons=0, beacon_contacts=all, operator=none", \
     $s2 using ($1*0.849953690855):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, beacons=2, beacon_contacts=all, operator=scripted", \
     $s3 using ($1*0.875452301581):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 2 pt 5 title "Without HSI, beacons=2, beacon_contacts=all, operator=scripted", \
     $s4 using ($1*0.901715870629):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 1 pt 7 title "With HSI, beacons=2, beacon_contacts=all, operator=scripted:crowd", \
     $s5 using ($1*0.928767346747):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 2 pt 5 title "Without HSI, beacons=2, beacon_contacts=all, operator=scripted:crowd", \
     $s6 using ($1*0.95663036715):2:3 with yerrorlines lw 1.5 lc rgb "#ccbb44" dt 1 pt 7 title "With HSI, beacons=2, beacon_contacts=all, operator=scripted:crowd_lag_share_025", \
     $s8 using ($1*0.985329278164):2:3 with yerrorlines lw 1.5 lc rgb "#66ccee" dt 1 pt 7 title "With HSI, beacons=2, beacon_contacts=all, operator=scripted:crowd_lag_share_075", \
     $s10 using ($1*1.01488915651):2:3 with yerrorlines lw 1.5 lc rgb "#aa3377" dt 1 pt 7 title "With HSI, beacons=2, beacon_contacts=all, operator=scripted:crowd_one_beacon", \
     $s12 using ($1*1.0453358312):2:3 with yerrorlines lw 1.5 lc rgb "#bbbbbb" dt 1 pt 7 title "With HSI, beacons=2, beacon_contacts=all, operator=scripted:crowd_share_source", \
     $s14 using ($1*1.07669590614):2:3 with yerrorlines lw 1.5 lc rgb "#000000" dt 1 pt 7 title "With HSI, beacons=2, beacon_contacts=walls, operator=scripted", \
     $s16 using ($1*1.10899678332):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 1 pt 7 title "With HSI, beacons=4, beacon_contacts=all, operator=scripted", \
     $s17 using ($1*1.14226668682):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, beacons=4, beacon_contacts=all, operator=scripted", \
     $s18 using ($1*1.17653468743):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, beacons=4, beacon_contacts=all, operator=scripted:crowd", \
     $s19 using ($1*1.21183072805):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 2 pt 5 title "Without HSI, beacons=4, beacon_contacts=all, operator=scripted:crowd"
set terminal svg size 800,880 dynamic noenhanced font "Arial,12"
set output "deposits_per_robot.svg"
replot
unset output
