#!/bin/sh
# Figures from the tables the study targets write (make figures):
#   results/figures/clamped_metrics.png   paper Fig. clamped_metrics (h_l, h_u, h, angles vs d)
#   results/figures/speed_accuracy.png    error against time per step, every validated case
#   results/figures/coupling_radius.png   lens error and stability against the transfer radius
#   results/figures/uniaxial_aspect.png   footprint aspect ratio for the three lateral edges
set -eu
mkdir -p results/figures
if [ -f results/clamped/table_coarse.csv ]; then
gnuplot <<'GP'
set terminal pngcairo size 1200,900 font ",11"
set output "results/figures/clamped_metrics.png"
set datafile separator ","
set multiplot layout 2,2 title "Clamped sheet, coarse meshes"
set xlabel "d / R0"; set key left
set ylabel "height"
plot for [th in "60 90 120"] "< awk -F, -v t=".th." 'NR>1 && $2==t' results/clamped/table_coarse.csv" u 1:7 w lp t "h_l, ".th, \
     for [th in "60 90 120"] "< awk -F, -v t=".th." 'NR>1 && $2==t' results/clamped/table_coarse.csv" u 1:8 w lp dt 2 t "h_u, ".th
set ylabel "h = h_l + h_u"
plot for [th in "60 90 120"] "< awk -F, -v t=".th." 'NR>1 && $2==t' results/clamped/table_coarse.csv" u 1:9 w lp t th." deg"
set ylabel "angle (deg)"
plot for [th in "60 90 120"] "< awk -F, -v t=".th." 'NR>1 && $2==t' results/clamped/table_coarse.csv" u 1:10 w lp t "theta_l, ".th, \
     for [th in "60 90 120"] "< awk -F, -v t=".th." 'NR>1 && $2==t' results/clamped/table_coarse.csv" u 1:11 w lp dt 2 t "theta_u, ".th
set ylabel "theta_l + theta_u (deg)"
plot for [th in "60 90 120"] "< awk -F, -v t=".th." 'NR>1 && $2==t' results/clamped/table_coarse.csv" u 1:12 w lp t th." deg"
unset multiplot
GP
fi
if [ -f results/speed_accuracy.csv ]; then
gnuplot <<'GP'
set terminal pngcairo size 900,820 font ",11"
set output "results/figures/speed_accuracy.png"
set termoption noenhanced
set datafile separator ","
set logscale xy; set grid
set xlabel "wall time per step on 2 cores (s); free drop: two solves (Heun)"; set ylabel "relative error"
set title "Speed against accuracy: error of a quantity with an exact answer"
set key outside below Left reverse; set xrange [0.003:3]
plot "< awk -F, 'NR>1 && $1==\"free-drop-l2\" {print $5\",\"($4<0?-$4:$4)\",\"$2}' results/speed_accuracy.csv" u 1:2 w lp pt 7 t "free drop l=2 decay rate (sphere 1,2,3)", \
     "" u 1:2:3 w labels offset 1,1 notitle, \
     "< awk -F, 'NR>1 && $1==\"rigid-60-radius\" {print $5\",\"($4<0?-$4:$4)\",\"$2}' results/speed_accuracy.csv" u 1:2 w lp pt 5 t "rigid 60 deg contact radius (coarse, fine; LU reused)", \
     "" u 1:2:3 w labels offset 1,-1 notitle, \
     "< awk -F, 'NR>1 && $1==\"lens-h_l\" {print $5\",\"($4<0?-$4:$4)\",\"$2}' results/speed_accuracy.csv" u 1:2 w lp pt 9 t "Neumann lens h_l on the sheet (coarse, fine; contact-line ellipse)", \
     "" u 1:2:3 w labels offset 1,1 notitle, \
     "< awk -F, 'NR>1 && $1==\"lens-h_l-disc\" {print $5\",\"($4<0?-$4:$4)\",\"$2}' results/speed_accuracy.csv" u 1:2 w lp pt 8 dt 2 t "Neumann lens h_l, plain disc transfer", \
     "< awk -F, 'NR>1 && $1==\"lens-h_l-graded\" {print $5\",\"($4<0?-$4:$4)\",\"$2}' results/speed_accuracy.csv" u 1:2 w p pt 11 t "Neumann lens h_l, graded sheets g1..g4, g1i..g4i (make convergence; run's s/step)", \
     "< awk -F, 'NR>1 && $1==\"lens-h_l-ring\" {print $5\",\"($4<0?-$4:$4)\",\"$2}' results/speed_accuracy.csv" u 1:2 w p pt 13 t "Neumann lens h_l, ring transfer on r1..r4, r1f..r4f (the tension default; run's s/step at 1 thread)"
GP
fi
if [ -f results/isotropic/table.csv ]; then
gnuplot <<'GP'
set terminal pngcairo size 1300,450 font ",11"
set output "results/figures/isotropic_stress_focal.png"
set datafile separator ","
set multiplot layout 1,3 title "Isotropic stretch, d = 0.02, Young angle 90 deg, coarse meshes"
set xlabel "r"; set ylabel "T_{phiphi}"; set key top left; set grid
plot for [e in "0 0.01 0.02 0.03 0.05"] "results/isotropic/e".e."/stress_profile.csv" u 1:3 every ::1 w lp t "e = ".e
set ylabel "T_{rr}"
plot for [e in "0 0.01 0.02 0.03 0.05"] "results/isotropic/e".e."/stress_profile.csv" u 1:2 every ::1 w lp t "e = ".e
set xlabel "strain e"; set ylabel "focal length f / R0"
plot "results/isotropic/table.csv" u 1:10 every ::1 w lp pt 7 t "lens maker, n = 1.46"
unset multiplot
GP
fi
if [ -f results/coupling/table.csv ]; then
gnuplot <<'GP'
set terminal pngcairo size 1200,450 font ",11"
set output "results/figures/coupling_radius.png"
set termoption noenhanced
set datafile separator ","
set multiplot layout 1,2 title "Droplet-sheet transfer radius (coarse meshes): accuracy of the Neumann lens, stability of the clamped scene"
set xlabel "coupling radius rho / sheet edge (0 = barycentric)"; set grid; set key top left
set ylabel "error (relative; angles in deg/100)"
plot "< awk -F, 'NR>1 && $2==\"lens\" && $3==0 && $20==0' results/coupling/table.csv" u 1:(abs($13)) w lp pt 7 t "|h_l| rel", \
     "" u 1:(abs($14)) w lp pt 5 t "|h_u| rel", \
     "" u 1:(abs($15)/100) w lp pt 9 t "|theta_l| deg/100", \
     "" u 1:(abs($16)/100) w lp pt 11 t "|theta_u| deg/100", \
     "" u 1:(abs($17)) w lp pt 13 t "|a| rel", \
     "< awk -F, 'NR>1 && $2==\"clamped\" && $3==0 && $20==0' results/coupling/table.csv" u 1:(abs($19-1)) w lp pt 4 lw 2 t "clamped: |aspect - 1| (symmetry)", \
     "< awk -F, 'NR>1 && $2==\"lens\" && $3==0 && $20==2.5' results/coupling/table.csv" u 1:(abs($13)) w p pt 6 ps 2.5 lc rgb "black" t "|h_l| rel, contact-line ellipse (line 2.5)"
set logscale y; set ylabel "largest shape speed, last quarter of the run (R0/tau0)"
set key top right font ",9"; set yrange [1e-4:1e4]
set label 1 "rho = 1: MLS singular (< 3 sheet vertices in reach), exit 3" at graph 0.05, graph 0.06
plot "< awk -F, 'NR>1 && $3==0 && $20==0 && $2==\"clamped\"' results/coupling/table.csv" u 1:7 w lp pt 7 t "clamped d = 0.02", \
     "< awk -F, 'NR>1 && $3==0 && $20==0 && $2==\"lens\"' results/coupling/table.csv" u 1:7 w lp pt 5 t "tension lens", \
     "< awk -F, 'NR>1 && $3==0 && $20==0 && $2==\"thin\"' results/coupling/table.csv" u 1:7 w lp pt 9 t "clamped d = 0.01, 60 deg", \
     "< awk -F, 'NR>1 && $3==0 && $20==2.5 && $2==\"clamped\"' results/coupling/table.csv" u 1:7 w p pt 6 ps 2.5 lc rgb "black" t "clamped d = 0.02, contact-line ellipse (line 2.5)", \
     "< awk -F, 'NR>1 && $3==0 && $20==2.5 && $2==\"thin\"' results/coupling/table.csv" u 1:7 w p pt 8 ps 2.5 lc rgb "black" t "clamped d = 0.01, ellipse (rho 1.1 chatters)", \
     5e-3 w l dt 2 t "equilibrium speed tolerance"
unset multiplot
GP
fi
if [ -f results/uniaxial/table.csv ]; then
gnuplot <<'GP'
set terminal pngcairo size 700,450 font ",11"
set output "results/figures/uniaxial_aspect.png"
set termoption noenhanced
set datafile separator ","
set style data histograms; set style histogram clustered gap 1; set style fill solid 0.6
set ylabel "contact-line aspect ratio dx/dy"; set yrange [1:*]; set grid y; set key top left
set title "Uniaxial stretch e = 0.15, d = 0.02, Young angle 90 deg"
plot "< awk -F, 'NR>1 && $15==\"coarse\"' results/uniaxial/table.csv" u 5:xtic(1) t "coarse meshes", \
     "< awk -F, 'NR>1 && $15==\"fine\"' results/uniaxial/table.csv" u 5 t "fine meshes"
GP
fi
ls results/figures
