set terminal pngcairo size 1200,520 font 'sans,10' noenhanced
set output 'scaling.png'
$d0 << EOD
162 0.0108048 979.451 0.0124629 1129.75
642 0.0317731 3828.96 0.0493896 5951.92
2562 0.197097 48071.1 0.197097 48071.1
10242 0.716324 353033 0.787927 388322
40962 3.78289 3.74973e+06 3.15125 3.12363e+06
163842 19.9082 3.95974e+07 12.6045 2.50704e+07
EOD
$d1 << EOD
162 0.0164019 82.6017 0.0112763 56.7889
642 0.0492913 330.004 0.0446876 299.182
2562 0.178333 2416.37 0.178333 2416.37
10242 0.735268 20131.6 0.712918 19519.7
40962 3.47042 191111 2.85124 157014
163842 18.4907 2.27025e+06 11.4046 1.40023e+06
EOD
$d2 << EOD
162 0.0186781 94.065 0.0115451 58.1423
642 0.0500981 335.405 0.0457525 306.312
2562 0.182583 2473.96 0.182583 2473.96
10242 0.778957 21327.8 0.729907 19984.8
40962 3.52493 194113 2.9192 160756
163842 19.6075 2.40736e+06 11.6763 1.43359e+06
EOD
$d3 << EOD
162 0.0230255 5.52611 0.0294339 7.06412
642 0.0778635 18.6872 0.116645 27.9948
2562 0.46549 111.718 0.46549 111.718
10242 2.32118 557.084 1.86087 446.61
40962 21.6321 5191.7 7.44241 1786.18
163842 114.596 27503.1 29.7684 7144.44
EOD
set multiplot layout 1,2 title 'Cost of a step against vertices (icosphere levels 2..7, one thread; dashed: the per-vertex cost held at level 4''s)'
set grid
set logscale xy
set autoscale xfix
set offsets graph 0.03, graph 0.03, 0, 0
set key top left font ',8'
set xlabel 'vertices'
set format y '%g'
set title 'ms per step'
set ylabel 'ms per step (median)'
plot $d0 using 1:2 with linespoints lt 1 pt 7 title 'explicit_euler', \
     $d0 using 1:4 with lines lt 1 dt 2 notitle, \
     $d1 using 1:2 with linespoints lt 2 pt 7 title 'symplectic_euler', \
     $d1 using 1:4 with lines lt 2 dt 2 notitle, \
     $d2 using 1:2 with linespoints lt 3 pt 7 title 'velocity_verlet', \
     $d2 using 1:4 with lines lt 3 dt 2 notitle, \
     $d3 using 1:2 with linespoints lt 4 pt 7 title 'implicit_euler', \
     $d3 using 1:4 with lines lt 4 dt 2 notitle
set title 'ms per simulated second (explicit at their stable dt, implicit Euler at its fixed dt)'
set ylabel 'ms per simulated second'
plot $d0 using 1:3 with linespoints lt 1 pt 7 title 'explicit_euler', \
     $d0 using 1:5 with lines lt 1 dt 2 notitle, \
     $d1 using 1:3 with linespoints lt 2 pt 7 title 'symplectic_euler', \
     $d1 using 1:5 with lines lt 2 dt 2 notitle, \
     $d2 using 1:3 with linespoints lt 3 pt 7 title 'velocity_verlet', \
     $d2 using 1:5 with lines lt 3 dt 2 notitle, \
     $d3 using 1:3 with linespoints lt 4 pt 7 title 'implicit_euler', \
     $d3 using 1:5 with lines lt 4 dt 2 notitle
unset multiplot
