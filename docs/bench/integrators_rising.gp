set terminal pngcairo size 900,560 font 'sans,10' noenhanced
set datafile separator ','
set key outside right font ',8'
set grid
set logscale xy
set output 'integrators_rising.png'
set title 'Rising, drifting balloon: centroid error against a fine-dt reference vs wall time'
set xlabel 'wall time (s)'
set ylabel 'position error (m)'
plot 'integrators_rising.csv' using (($1==2 && strcol(2) eq 'explicit_euler' && strcol(7) eq 'ok') ? $5 : 1/0):6 with linespoints title 'explicit_euler L2', \
     'integrators_rising.csv' using (($1==2 && strcol(2) eq 'symplectic_euler' && strcol(7) eq 'ok') ? $5 : 1/0):6 with linespoints title 'symplectic_euler L2', \
     'integrators_rising.csv' using (($1==2 && strcol(2) eq 'velocity_verlet' && strcol(7) eq 'ok') ? $5 : 1/0):6 with linespoints title 'velocity_verlet L2', \
     'integrators_rising.csv' using (($1==2 && strcol(2) eq 'implicit_euler' && strcol(7) eq 'ok') ? $5 : 1/0):6 with linespoints title 'implicit_euler L2', \
     'integrators_rising.csv' using (($1==2 && strcol(2) eq 'bdf2' && strcol(7) eq 'ok') ? $5 : 1/0):6 with linespoints title 'bdf2 L2', \
     'integrators_rising.csv' using (($1==3 && strcol(2) eq 'explicit_euler' && strcol(7) eq 'ok') ? $5 : 1/0):6 with linespoints title 'explicit_euler L3', \
     'integrators_rising.csv' using (($1==3 && strcol(2) eq 'symplectic_euler' && strcol(7) eq 'ok') ? $5 : 1/0):6 with linespoints title 'symplectic_euler L3', \
     'integrators_rising.csv' using (($1==3 && strcol(2) eq 'velocity_verlet' && strcol(7) eq 'ok') ? $5 : 1/0):6 with linespoints title 'velocity_verlet L3', \
     'integrators_rising.csv' using (($1==3 && strcol(2) eq 'implicit_euler' && strcol(7) eq 'ok') ? $5 : 1/0):6 with linespoints title 'implicit_euler L3', \
     'integrators_rising.csv' using (($1==3 && strcol(2) eq 'bdf2' && strcol(7) eq 'ok') ? $5 : 1/0):6 with linespoints title 'bdf2 L3', \
     'integrators_rising.csv' using (($1==4 && strcol(2) eq 'explicit_euler' && strcol(7) eq 'ok') ? $5 : 1/0):6 with linespoints title 'explicit_euler L4', \
     'integrators_rising.csv' using (($1==4 && strcol(2) eq 'symplectic_euler' && strcol(7) eq 'ok') ? $5 : 1/0):6 with linespoints title 'symplectic_euler L4', \
     'integrators_rising.csv' using (($1==4 && strcol(2) eq 'velocity_verlet' && strcol(7) eq 'ok') ? $5 : 1/0):6 with linespoints title 'velocity_verlet L4', \
     'integrators_rising.csv' using (($1==4 && strcol(2) eq 'implicit_euler' && strcol(7) eq 'ok') ? $5 : 1/0):6 with linespoints title 'implicit_euler L4', \
     'integrators_rising.csv' using (($1==4 && strcol(2) eq 'bdf2' && strcol(7) eq 'ok') ? $5 : 1/0):6 with linespoints title 'bdf2 L4', \
     'integrators_rising.csv' using (($1==5 && strcol(2) eq 'explicit_euler' && strcol(7) eq 'ok') ? $5 : 1/0):6 with linespoints title 'explicit_euler L5', \
     'integrators_rising.csv' using (($1==5 && strcol(2) eq 'symplectic_euler' && strcol(7) eq 'ok') ? $5 : 1/0):6 with linespoints title 'symplectic_euler L5', \
     'integrators_rising.csv' using (($1==5 && strcol(2) eq 'velocity_verlet' && strcol(7) eq 'ok') ? $5 : 1/0):6 with linespoints title 'velocity_verlet L5', \
     'integrators_rising.csv' using (($1==5 && strcol(2) eq 'implicit_euler' && strcol(7) eq 'ok') ? $5 : 1/0):6 with linespoints title 'implicit_euler L5', \
     'integrators_rising.csv' using (($1==5 && strcol(2) eq 'bdf2' && strcol(7) eq 'ok') ? $5 : 1/0):6 with linespoints title 'bdf2 L5'
