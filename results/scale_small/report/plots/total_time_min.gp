# forager report --group-by robots,beacons,perception,beacon_contacts,operator,priorities: Total time (total_time_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot total_time_min.gp
$s0 << EOD
6 14.2138333333 0.554760208458 5
12 40.4245 7.56943429561 5
24 154.111833333 10.6616720077 4
EOD
$s1 << EOD
6 27.7141666667 2.06059713568 5
12 66.4031666667 19.7658085958 5
24 170.83225 40.5824695636 4
EOD
$s2 << EOD
6 12.9871666667 0.376313256034 5
12 35.3728333333 4.62163700555 5
24 160.996277778 24.1084204592 3
EOD
$s3 << EOD
6 27.7141666667 2.06059713568 5
12 66.4031666667 19.7658085958 5
24 170.83225 40.5824695636 4
EOD
$s4 << EOD
6 18.2438333333 2.42387356427 5
12 54.3375 7.4257346812 5
EOD
$s5 << EOD
6 27.7141666667 2.06059713568 5
12 66.4031666667 19.7658085958 5
24 170.83225 40.5824695636 4
EOD
$s6 << EOD
6 13.4511666667 3.65909115158 5
12 29.1065 6.12026000265 5
24 99.6538333333 20.9888921152 5
EOD
$s7 << EOD
6 27.7141666667 2.06059713568 5
12 66.4031666667 19.7658085958 5
24 170.83225 40.5824695636 4
EOD
$s8 << EOD
6 17.5615 3.61322251521 5
12 54.5315 6.95947439746 5
EOD
$s9 << EOD
6 27.7141666667 2.06059713568 5
12 66.4031666667 19.7658085958 5
EOD
$s10 << EOD
6 13.4365 2.30676974722 5
12 38.1848333333 1.70080756962 5
24 166.028083333 22.0981807268 4
EOD
$s11 << EOD
6 23.4805 6.65154278261 5
12 50.0871666667 8.42786255359 5
24 168.681833333 27.8381516122 4
EOD
$s12 << EOD
6 17.2188333333 3.5429376935 5
EOD
$s13 << EOD
6 20.3935 8.37046228645 4
EOD
$s14 << EOD
6 11.7338333333 1.28582247781 5
EOD
$s15 << EOD
6 20.3935 8.37046228645 4
EOD
$s16 << EOD
12 43.4155 3.86645319095 5
24 147.806166667 10.8201256411 5
EOD
$s17 << EOD
12 59.7168333333 10.9908756349 5
24 148.94975 8.16401094858 4
EOD
$s18 << EOD
12 28.7565 2.33631844766 5
24 78.4391666667 10.69693353 5
EOD
$s19 << EOD
12 59.7168333333 10.9908756349 5
24 148.94975 8.16401094858 4
EOD
set title "Total time against robots (mean and sd over runs)\nbeacon_contacts=all in every line"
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
set output "total_time_min.png"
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
set output "total_time_min.svg"
replot
unset output
