# forager report --group-by robots,beacons,perception,beacon_contacts,operator,priorities: Average time per deposit (avg_time_per_deposit_min) against robots.
# Each line: one approach and combination of the other keys; points: the mean over the group's complete runs, error bars: the sample sd (none for
# n = 1). Lines are shifted a little along x so that their error bars stay apart.
# Data: x mean sd n. Rerun with: gnuplot avg_time_per_deposit_min.gp
$s0 << EOD
6 6.36936111111 0.348765357089 5
12 18.7142407407 3.22676961125 5
24 51.7080656328 6.91907140874 4
EOD
$s1 << EOD
6 9.93673888889 1.64887809345 5
12 23.9314701178 0.860456714566 5
24 58.9177747585 8.96643811577 4
EOD
$s2 << EOD
6 5.838 0.0962875007112 5
12 15.9208863636 1.22020208341 5
24 55.2737674663 5.23408694994 3
EOD
$s3 << EOD
6 9.93673888889 1.64887809345 5
12 23.9314701178 0.860456714566 5
24 58.9177747585 8.96643811577 4
EOD
$s4 << EOD
6 8.15385185185 1.27742054328 5
12 22.1120353535 2.59361222272 5
EOD
$s5 << EOD
6 9.93673888889 1.64887809345 5
12 23.9314701178 0.860456714566 5
24 58.9177747585 8.96643811577 4
EOD
$s6 << EOD
6 5.86623518519 0.663039949059 5
12 12.4747302189 0.690975226313 5
24 33.7329502923 1.84997992686 5
EOD
$s7 << EOD
6 9.93673888889 1.64887809345 5
12 23.9314701178 0.860456714566 5
24 58.9177747585 8.96643811577 4
EOD
$s8 << EOD
6 7.58962222222 1.25911810894 5
12 23.3929719697 4.59310516414 5
EOD
$s9 << EOD
6 9.93673888889 1.64887809345 5
12 23.9314701178 0.860456714566 5
EOD
$s10 << EOD
6 5.87375 0.653508043061 5
12 16.4664490741 1.23659449673 5
24 61.8808565922 11.9175863329 4
EOD
$s11 << EOD
6 10.0644444444 2.48286094384 5
12 20.5474814815 3.6353024137 5
24 56.7225731729 4.6891013077 4
EOD
$s12 << EOD
6 6.44794444444 0.393257682618 5
EOD
$s13 << EOD
6 8.48009259259 0.600003432918 4
EOD
$s14 << EOD
6 5.36331481481 0.815506657043 5
EOD
$s15 << EOD
6 8.48009259259 0.600003432918 4
EOD
$s16 << EOD
12 19.5302579966 3.33556010801 5
24 52.0015017437 3.03999261754 5
EOD
$s17 << EOD
12 19.757837963 1.76859407111 5
24 60.9271472424 6.85177886837 4
EOD
$s18 << EOD
12 11.8650342593 1.98744058992 5
24 29.7447456299 2.93610520383 5
EOD
$s19 << EOD
12 19.757837963 1.76859407111 5
24 60.9271472424 6.85177886837 4
EOD
set title "Average time per deposit against robots (mean and sd over runs)\nbeacon_contacts=all in every line"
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
set output "avg_time_per_deposit_min.png"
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
set output "avg_time_per_deposit_min.svg"
replot
unset output
