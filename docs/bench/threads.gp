set terminal pngcairo size 900,560 font 'sans,10' noenhanced
set output 'threads.png'
set grid
$t0 << EOD
1 1
2 0.218043
4 0.213626
EOD
$t1 << EOD
1 1
2 0.344322
4 0.287218
EOD
$t2 << EOD
1 1
2 0.17084
4 0.186416
EOD
$t3 << EOD
1 1
2 0.335584
4 0.320829
EOD
$t4 << EOD
1 1
2 0.615101
4 0.590842
EOD
$t5 << EOD
1 1
2 0.93674
4 0.902144
EOD
$t6 << EOD
1 1
2 0.9742
4 0.962459
EOD
$t7 << EOD
1 1
2 0.996378
4 1.02923
EOD
set title 'Speed-up of a step against threads, icosphere level 6 (40962 vertices), 2 hardware threads'
set xlabel 'threads asked for'
set ylabel 'speed-up (ms per step with 1 thread / with N)'
set key top right font ',8'
set xrange [0.5:*]
set yrange [0:3]
set xtics 1
plot (x < 2 ? x : 2) with lines dt 2 lc rgb 'gray' title 'ideal on 2 cores', \
     1 with lines dt 3 lc rgb 'black' title 'no speed-up', \
     $t0 using 1:2 with linespoints lt 1 pt 6 dt 4 title 'explicit_euler, OMP_WAIT_POLICY default', \
     $t1 using 1:2 with linespoints lt 2 pt 6 dt 4 title 'symplectic_euler, OMP_WAIT_POLICY default', \
     $t2 using 1:2 with linespoints lt 3 pt 6 dt 4 title 'velocity_verlet, OMP_WAIT_POLICY default', \
     $t3 using 1:2 with linespoints lt 4 pt 6 dt 4 title 'implicit_euler, OMP_WAIT_POLICY default', \
     $t4 using 1:2 with linespoints lt 1 pt 7 dt 1 title 'explicit_euler, OMP_WAIT_POLICY passive', \
     $t5 using 1:2 with linespoints lt 2 pt 7 dt 1 title 'symplectic_euler, OMP_WAIT_POLICY passive', \
     $t6 using 1:2 with linespoints lt 3 pt 7 dt 1 title 'velocity_verlet, OMP_WAIT_POLICY passive', \
     $t7 using 1:2 with linespoints lt 4 pt 7 dt 1 title 'implicit_euler, OMP_WAIT_POLICY passive'
