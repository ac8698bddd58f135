set terminal pngcairo size 900,560 font 'sans,10' noenhanced
set datafile separator ','
set key outside right font ',8'
set grid
set logscale xy
set output 'geometry.png'
set title 'Icosphere: volume and area error, and the cost of validation, against size'
set xlabel 'faces'
set ylabel 'relative error / seconds'
plot 'geometry.csv' using 3:4 with linespoints title 'volume error', \
     'geometry.csv' using 3:5 with linespoints title 'area error', \
     'geometry.csv' using 3:6 with linespoints title 'validation (s: topology checks and CGAL self-intersections)', \
     'geometry.csv' using 3:7 with linespoints title 'volume + area (s, ours)'
