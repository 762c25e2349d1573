# CPU seconds of the whole synthesis (both steps, exact checks) against q, per relaxation,
# from bench/relax_bench's CSV:
#   gnuplot -e "csv='relax.csv'; png='docs/relax_bench.png'" bench/relax_plot.gp
set terminal pngcairo size 800,500
set output png
set datafile separator ","
set logscale y
set xlabel "varying entries q (chain of q robots: n = 4q; 'n=16': 4 robots, the first q nonlinear)"
set ylabel "CPU seconds (process + solver children)"
set key top left
set grid
# columns: robots,n,q,relaxation,blocks,certified,solves,wall_s,cpu_s,...
plot csv using (strcol(4) eq "vertices" && $2 == 4*$3 ? $3 : 1/0):9 with linespoints title "vertices, chain (n = 4q)", \
     csv using (strcol(4) eq "d-scaling" && $2 == 4*$3 ? $3 : 1/0):9 with linespoints title "d-scaling, chain (n = 4q)", \
     csv using (strcol(4) eq "vertices" && $2 == 16 ? $3 : 1/0):9 with points pt 6 ps 1.5 title "vertices, n = 16", \
     csv using (strcol(4) eq "d-scaling" && $2 == 16 ? $3 : 1/0):9 with points pt 4 ps 1.5 title "d-scaling, n = 16"
