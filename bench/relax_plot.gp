# CPU seconds of the whole synthesis (both steps, exact checks) against q, per relaxation,
# from bench/relax_bench's CSV:
#   gnuplot -e "csv='relax.csv'; png='docs/relax_bench.png'" bench/relax_plot.gp
set terminal pngcairo size 800,500
set output png
set datafile separator ","
set logscale y
set xlabel "varying entries q"
set ylabel "CPU seconds (process + solver children)"
set key bottom right
set grid
# columns: robots,n,q,relaxation,blocks,certified,solves,wall_s,cpu_s,...
series(r, chain) = sprintf("< awk -F, '$4 == \"%s\" && ($2 == 4 * $3) == %d' %s", r, chain, csv)
plot series("vertices", 1) using 3:9 with linespoints pt 7 title "vertices, chain of q robots (n = 4q)", \
     series("d-scaling", 1) using 3:9 with linespoints pt 5 title "d-scaling, chain of q robots (n = 4q)", \
     series("vertices", 0) using 3:9 with linespoints pt 6 title "vertices, 4 robots (n = 16), q of them nonlinear", \
     series("d-scaling", 0) using 3:9 with linespoints pt 4 title "d-scaling, 4 robots (n = 16), q of them nonlinear"
