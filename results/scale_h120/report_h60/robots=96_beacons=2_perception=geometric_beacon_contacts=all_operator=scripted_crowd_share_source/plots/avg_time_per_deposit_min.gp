# forager report: box plot of Average time per deposit (avg_time_per_deposit_min).
# Box Q1..Q3 (type-7 quantiles), line at the median, whiskers to the most extreme
# values within 1.5 IQR of the box, points beyond them: outliers (see report.md).
# Rerun with: gnuplot avg_time_per_deposit_min.gp
$box << EOD
# x whisker_low q1 median q3 whisker_high
1 38.0147222222 38.925 39.6659090909 41.4788888889 44.3646666667
EOD
set title "Average time per deposit"
set ylabel "minutes"
set xrange [0.4:2.6]
set xtics ("With HSI (n=5)" 1, "Without HSI (n=0)" 2)
set offsets 0, 0, graph 0.05, graph 0.05
set grid ytics
set key off
set boxwidth 0.45
set style fill solid 0.3 border -1
set bars 2
set terminal pngcairo size 800,600 noenhanced font ",12"
set output "avg_time_per_deposit_min.png"
plot $box using 1:3:2:6:5 with candlesticks whiskerbars 0.5 lc rgb "#4477aa" lw 1.5, \
     $box using 1:4:4:4:4 with candlesticks lc rgb "black" lw 2.5
set terminal svg size 800,600 dynamic noenhanced font "Arial,12"
set output "avg_time_per_deposit_min.svg"
replot
unset output
