# forager report: box plot of Wandering time (wandering_time_min).
# Box Q1..Q3 (type-7 quantiles), line at the median, whiskers to the most extreme
# values within 1.5 IQR of the box, points beyond them: outliers (see report.md).
# Rerun with: gnuplot wandering_time_min.gp
$box << EOD
# x whisker_low q1 median q3 whisker_high
1 5.31388888889 5.78808333333 6.10361111111 7.18847222222 8.08944444444
2 46.7181944444 53.4804166667 56.9690277778 66.4584722222 70.8740277778
EOD
$outliers << EOD
1 10.4866944444
1 11.5791944444
2 94.1051388889
EOD
set title "Wandering time"
set ylabel "minutes"
set xrange [0.4:2.6]
set xtics ("With HSI (n=15)" 1, "Without HSI (n=15)" 2)
set offsets 0, 0, graph 0.05, graph 0.05
set grid ytics
set key off
set boxwidth 0.45
set style fill solid 0.3 border -1
set bars 2
set terminal pngcairo size 800,600 enhanced font ",12"
set output "wandering_time_min.png"
plot $box using 1:3:2:6:5 with candlesticks whiskerbars 0.5 lc rgb "#4477aa" lw 1.5, \
     $box using 1:4:4:4:4 with candlesticks lc rgb "black" lw 2.5, \
     $outliers using 1:2 with points pt 6 ps 1.3 lc rgb "#cc3311"
set terminal svg size 800,600 dynamic enhanced font "Arial,12"
set output "wandering_time_min.svg"
replot
unset output
