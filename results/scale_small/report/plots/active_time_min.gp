# forager report --group-by robots,beacons,perception,beacon_contacts,operator,priorities: Active time (active_time_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot active_time_min.gp
$s0 << EOD
6 12.2865333333 0.403848357568 5
12 33.8439472222 6.001340752 5
24 128.166755208 7.42775813314 4
EOD
$s1 << EOD
6 0.860916666667 0.563304719304 5
12 0.799013888889 0.21300635025 5
24 1.62702083333 0.322290965887 4
EOD
$s2 << EOD
6 11.1935777778 0.364233835339 5
12 29.9740888889 3.99188744227 5
24 135.112928241 22.7601028713 3
EOD
$s3 << EOD
6 0.860916666667 0.563304719304 5
12 0.799013888889 0.21300635025 5
24 1.62702083333 0.322290965887 4
EOD
$s4 << EOD
6 15.6575888889 2.07616724703 5
12 46.3522888889 6.31884975825 5
EOD
$s5 << EOD
6 0.860916666667 0.563304719304 5
12 0.799013888889 0.21300635025 5
24 1.62702083333 0.322290965887 4
EOD
$s6 << EOD
6 11.8803722222 3.30647293436 5
12 23.9601777778 4.5776991408 5
24 76.2712944444 16.3723665565 5
EOD
$s7 << EOD
6 0.860916666667 0.563304719304 5
12 0.799013888889 0.21300635025 5
24 1.62702083333 0.322290965887 4
EOD
$s8 << EOD
6 15.4454722222 3.19032993723 5
12 47.8973555556 5.96825440776 5
EOD
$s9 << EOD
6 0.860916666667 0.563304719304 5
12 0.799013888889 0.21300635025 5
EOD
$s10 << EOD
6 11.6113055556 1.95186364836 5
12 32.1465083333 1.50699394083 5
24 142.419654514 17.8292577173 4
EOD
$s11 << EOD
6 0.832194444444 0.355891139376 5
12 1.0876 0.413562244613 5
24 1.68842708333 0.114492702303 4
EOD
$s12 << EOD
6 14.7077944444 2.88099219091 5
EOD
$s13 << EOD
6 1.21016666667 0.7619781659 4
EOD
$s14 << EOD
6 10.0753666667 1.162849747 5
EOD
$s15 << EOD
6 1.21016666667 0.7619781659 4
EOD
$s16 << EOD
12 36.2155 3.25269314863 5
24 121.270551389 9.43733366578 5
EOD
$s17 << EOD
12 0.859905555556 0.299653002832 5
24 1.2818125 0.43554422123 4
EOD
$s18 << EOD
12 24.878975 1.97651298918 5
24 65.9613583333 7.89566171796 5
EOD
$s19 << EOD
12 0.859905555556 0.299653002832 5
24 1.2818125 0.43554422123 4
EOD
set title "Active time against robots (mean and sd over runs)\nbeacon_contacts=all in every line"
set xlabel "robots"
set ylabel "minutes"
set grid
set key below left Left reverse
set bars 1.5
set xtics ("6" 6, "12" 12, "24" 24)
set logscale x 2
set xrange [4.8:30]
set offsets 0, 0, graph 0.05, graph 0.05
set terminal pngcairo size 800,1000 noenhanced font ",12"
set output "active_time_min.png"
plot $s0 using ($1*0.755172845653):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 1 pt 7 title "With HSI, beacons=2, perception=geometric, operator=scripted, priorities=(green>cyan, cyan>green) repeated", \
     $s1 using ($1*0.777828031023):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, beacons=2, perception=geometric, operator=scripted, priorities=(green>cyan, cyan>green) repeated", \
     $s2 using ($1*0.801162871953):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, beacons=2, perception=geometric, operator=scripted, priorities=green>cyan 1/2, cyan>green 1/2", \
     $s3 using ($1*0.825197758112):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 2 pt 5 title "Without HSI, beacons=2, perception=geometric, operator=scripted, priorities=green>cyan 1/2, cyan>green 1/2", \
     $s4 using ($1*0.849953690855):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 1 pt 7 title "With HSI, beacons=2, perception=geometric, operator=scripted, priorities=green>cyan all", \
     $s5 using ($1*0.875452301581):2:3 with yerrorlines lw 1.5 lc rgb "#228833" dt 2 pt 5 title "Without HSI, beacons=2, perception=geometric, operator=scripted, priorities=green>cyan all", \
     $s6 using ($1*0.901715870629):2:3 with yerrorlines lw 1.5 lc rgb "#ccbb44" dt 1 pt 7 title "With HSI, beacons=2, perception=geometric, operator=scripted:crowd, priorities=green>cyan 1/2, cyan>green 1/2", \
     $s7 using ($1*0.928767346747):2:3 with yerrorlines lw 1.5 lc rgb "#ccbb44" dt 2 pt 5 title "Without HSI, beacons=2, perception=geometric, operator=scripted:crowd, priorities=green>cyan 1/2, cyan>green 1/2", \
     $s8 using ($1*0.95663036715):2:3 with yerrorlines lw 1.5 lc rgb "#66ccee" dt 1 pt 7 title "With HSI, beacons=2, perception=geometric, operator=scripted:park_unfollowed, priorities=green>cyan all", \
     $s9 using ($1*0.985329278164):2:3 with yerrorlines lw 1.5 lc rgb "#66ccee" dt 2 pt 5 title "Without HSI, beacons=2, perception=geometric, operator=scripted:park_unfollowed, priorities=green>cyan all", \
     $s10 using ($1*1.01488915651):2:3 with yerrorlines lw 1.5 lc rgb "#aa3377" dt 1 pt 7 title "With HSI, beacons=2, perception=rendered, operator=scripted, priorities=green>cyan 1/2, cyan>green 1/2", \
     $s11 using ($1*1.0453358312):2:3 with yerrorlines lw 1.5 lc rgb "#aa3377" dt 2 pt 5 title "Without HSI, beacons=2, perception=rendered, operator=scripted, priorities=green>cyan 1/2, cyan>green 1/2", \
     $s12 using ($1*1.07669590614):2:3 with yerrorlines lw 1.5 lc rgb "#bbbbbb" dt 1 pt 7 title "With HSI, beacons=4, perception=geometric, operator=scripted, priorities=green>cyan>pink>orange 1/3, cyan>pink>orange>green 1/6, pink>orange>green>cyan 1/3, orange>green>cyan>pink 1/6", \
     $s13 using ($1*1.10899678332):2:3 with yerrorlines lw 1.5 lc rgb "#bbbbbb" dt 2 pt 5 title "Without HSI, beacons=4, perception=geometric, operator=scripted, priorities=green>cyan>pink>orange 1/3, cyan>pink>orange>green 1/6, pink>orange>green>cyan 1/3, orange>green>cyan>pink 1/6", \
     $s14 using ($1*1.14226668682):2:3 with yerrorlines lw 1.5 lc rgb "#000000" dt 1 pt 7 title "With HSI, beacons=4, perception=geometric, operator=scripted:crowd, priorities=green>cyan>pink>orange 1/3, cyan>pink>orange>green 1/6, pink>orange>green>cyan 1/3, orange>green>cyan>pink 1/6", \
     $s15 using ($1*1.17653468743):2:3 with yerrorlines lw 1.5 lc rgb "#000000" dt 2 pt 5 title "Without HSI, beacons=4, perception=geometric, operator=scripted:crowd, priorities=green>cyan>pink>orange 1/3, cyan>pink>orange>green 1/6, pink>orange>green>cyan 1/3, orange>green>cyan>pink 1/6", \
     $s16 using ($1*1.21183072805):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 1 pt 7 title "With HSI, beacons=4, perception=geometric, operator=scripted, priorities=green>cyan>pink>orange 1/4, cyan>pink>orange>green 1/4, pink>orange>green>cyan 1/4, orange>green>cyan>pink 1/4", \
     $s17 using ($1*1.24818564989):2:3 with yerrorlines lw 1.5 lc rgb "#4477aa" dt 2 pt 5 title "Without HSI, beacons=4, perception=geometric, operator=scripted, priorities=green>cyan>pink>orange 1/4, cyan>pink>orange>green 1/4, pink>orange>green>cyan 1/4, orange>green>cyan>pink 1/4", \
     $s18 using ($1*1.28563121939):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 1 pt 7 title "With HSI, beacons=4, perception=geometric, operator=scripted:crowd, priorities=green>cyan>pink>orange 1/4, cyan>pink>orange>green 1/4, pink>orange>green>cyan 1/4, orange>green>cyan>pink 1/4", \
     $s19 using ($1*1.32420015597):2:3 with yerrorlines lw 1.5 lc rgb "#ee6677" dt 2 pt 5 title "Without HSI, beacons=4, perception=geometric, operator=scripted:crowd, priorities=green>cyan>pink>orange 1/4, cyan>pink>orange>green 1/4, pink>orange>green>cyan 1/4, orange>green>cyan>pink 1/4"
set terminal svg size 800,1000 dynamic noenhanced font "Arial,12"
set output "active_time_min.svg"
replot
unset output
