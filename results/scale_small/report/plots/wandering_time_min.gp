# forager report --group-by robots,beacons,perception,beacon_contacts,operator,priorities: Wandering time (wandering_time_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot wandering_time_min.gp
$s0 << EOD
6 1.9273 0.158803703612 5
12 6.58055277778 1.57255682266 5
24 25.945078125 4.96213241372 4
EOD
$s1 << EOD
6 26.85325 2.43353622315 5
12 65.6041527778 19.8073533084 5
24 169.205229167 40.6756725961 4
EOD
$s2 << EOD
6 1.79358888889 0.141285876303 5
12 5.39874444444 0.648250526599 5
24 25.883349537 2.23307417042 3
EOD
$s3 << EOD
6 26.85325 2.43353622315 5
12 65.6041527778 19.8073533084 5
24 169.205229167 40.6756725961 4
EOD
$s4 << EOD
6 2.58624444444 0.393496791208 5
12 7.98521111111 1.14054168262 5
EOD
$s5 << EOD
6 26.85325 2.43353622315 5
12 65.6041527778 19.8073533084 5
24 169.205229167 40.6756725961 4
EOD
$s6 << EOD
6 1.57079444444 0.681327531719 5
12 5.14632222222 1.84703810508 5
24 23.3825388889 5.89179725247 5
EOD
$s7 << EOD
6 26.85325 2.43353622315 5
12 65.6041527778 19.8073533084 5
24 169.205229167 40.6756725961 4
EOD
$s8 << EOD
6 2.11602777778 0.465311516604 5
12 6.63414444444 1.00154826202 5
EOD
$s9 << EOD
6 26.85325 2.43353622315 5
12 65.6041527778 19.8073533084 5
EOD
$s10 << EOD
6 1.82519444444 0.357638781553 5
12 6.038325 0.671760807594 5
24 23.6084288194 4.55030199199 4
EOD
$s11 << EOD
6 22.6483055556 6.75838601044 5
12 48.9995666667 8.34286078663 5
24 166.99340625 27.7549112996 4
EOD
$s12 << EOD
6 2.51103888889 0.709653361141 5
EOD
$s13 << EOD
6 19.1833333333 8.67923321039 4
EOD
$s14 << EOD
6 1.65846666667 0.22222205243 5
EOD
$s15 << EOD
6 19.1833333333 8.67923321039 4
EOD
$s16 << EOD
12 7.2 0.713954971001 5
24 26.5356152778 1.86392462496 5
EOD
$s17 << EOD
12 58.8569277778 10.7136761175 5
24 147.6679375 8.11375674624 4
EOD
$s18 << EOD
12 3.877525 0.420617044643 5
24 12.4778083333 3.58137446399 5
EOD
$s19 << EOD
12 58.8569277778 10.7136761175 5
24 147.6679375 8.11375674624 4
EOD
set title "Wandering time against robots (mean and sd over runs)\nbeacon_contacts=all in every line"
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
set output "wandering_time_min.png"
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
set output "wandering_time_min.svg"
replot
unset output
