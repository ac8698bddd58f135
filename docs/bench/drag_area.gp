set terminal pngcairo size 900,560 font 'sans,10' noenhanced
set datafile separator ','
set key outside right font ',8'
set grid
set logscale xy
set output 'drag_area.png'
set title 'Drag area: |error| against cost (reference: silhouette, 1024 grid, 16x16 outline)'
set xlabel 'seconds per evaluation (median)'
set ylabel '|A/A_ref - 1|'
set yrange [1e-7:2]
plot 'drag_area.csv' using ((strcol(1) eq 'bear.obj (concave)' && strcol(2) eq 'sphere') ? $4 : 1/0):(abs($6) < 1e-7 ? 1e-7 : abs($6)) with linespoints title 'bear.obj (concave): sphere', \
     'drag_area.csv' using ((strcol(1) eq 'bear.obj (concave)' && strcol(2) eq 'projection') ? $4 : 1/0):(abs($6) < 1e-7 ? 1e-7 : abs($6)) with linespoints title 'bear.obj (concave): projection', \
     'drag_area.csv' using ((strcol(1) eq 'bear.obj (concave)' && strcol(2) eq 'silhouette') ? $4 : 1/0):(abs($6) < 1e-7 ? 1e-7 : abs($6)) with linespoints title 'bear.obj (concave): silhouette', \
     'drag_area.csv' using ((strcol(1) eq 'bear.obj (concave)' && strcol(2) eq 'silhouette_refined') ? $4 : 1/0):(abs($6) < 1e-7 ? 1e-7 : abs($6)) with linespoints title 'bear.obj (concave): silhouette_refined', \
     'drag_area.csv' using ((strcol(1) eq 'ellipsoid (convex)' && strcol(2) eq 'sphere') ? $4 : 1/0):(abs($6) < 1e-7 ? 1e-7 : abs($6)) with linespoints title 'ellipsoid (convex): sphere', \
     'drag_area.csv' using ((strcol(1) eq 'ellipsoid (convex)' && strcol(2) eq 'projection') ? $4 : 1/0):(abs($6) < 1e-7 ? 1e-7 : abs($6)) with linespoints title 'ellipsoid (convex): projection', \
     'drag_area.csv' using ((strcol(1) eq 'ellipsoid (convex)' && strcol(2) eq 'silhouette') ? $4 : 1/0):(abs($6) < 1e-7 ? 1e-7 : abs($6)) with linespoints title 'ellipsoid (convex): silhouette', \
     'drag_area.csv' using ((strcol(1) eq 'ellipsoid (convex)' && strcol(2) eq 'silhouette_refined') ? $4 : 1/0):(abs($6) < 1e-7 ? 1e-7 : abs($6)) with linespoints title 'ellipsoid (convex): silhouette_refined', \
     'drag_area.csv' using ((strcol(1) eq 'heart_foil.obj (concave)' && strcol(2) eq 'sphere') ? $4 : 1/0):(abs($6) < 1e-7 ? 1e-7 : abs($6)) with linespoints title 'heart_foil.obj (concave): sphere', \
     'drag_area.csv' using ((strcol(1) eq 'heart_foil.obj (concave)' && strcol(2) eq 'projection') ? $4 : 1/0):(abs($6) < 1e-7 ? 1e-7 : abs($6)) with linespoints title 'heart_foil.obj (concave): projection', \
     'drag_area.csv' using ((strcol(1) eq 'heart_foil.obj (concave)' && strcol(2) eq 'silhouette') ? $4 : 1/0):(abs($6) < 1e-7 ? 1e-7 : abs($6)) with linespoints title 'heart_foil.obj (concave): silhouette', \
     'drag_area.csv' using ((strcol(1) eq 'heart_foil.obj (concave)' && strcol(2) eq 'silhouette_refined') ? $4 : 1/0):(abs($6) < 1e-7 ? 1e-7 : abs($6)) with linespoints title 'heart_foil.obj (concave): silhouette_refined', \
     'drag_area.csv' using ((strcol(1) eq 'twisty_long.obj (concave)' && strcol(2) eq 'sphere') ? $4 : 1/0):(abs($6) < 1e-7 ? 1e-7 : abs($6)) with linespoints title 'twisty_long.obj (concave): sphere', \
     'drag_area.csv' using ((strcol(1) eq 'twisty_long.obj (concave)' && strcol(2) eq 'projection') ? $4 : 1/0):(abs($6) < 1e-7 ? 1e-7 : abs($6)) with linespoints title 'twisty_long.obj (concave): projection', \
     'drag_area.csv' using ((strcol(1) eq 'twisty_long.obj (concave)' && strcol(2) eq 'silhouette') ? $4 : 1/0):(abs($6) < 1e-7 ? 1e-7 : abs($6)) with linespoints title 'twisty_long.obj (concave): silhouette', \
     'drag_area.csv' using ((strcol(1) eq 'twisty_long.obj (concave)' && strcol(2) eq 'silhouette_refined') ? $4 : 1/0):(abs($6) < 1e-7 ? 1e-7 : abs($6)) with linespoints title 'twisty_long.obj (concave): silhouette_refined'
