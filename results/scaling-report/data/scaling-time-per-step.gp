# scaling-time-per-step: written by `rrbench report`; `gnuplot scaling-time-per-step.gp` in this folder draws ../scaling-time-per-step.svg and ../scaling-time-per-step.png again.
do for [term in "svg png"] {
  reset
  set encoding utf8
  if (term eq "svg") {
    set terminal svg size 1100,640 noenhanced font "sans,11" background "#ffffff"
  } else {
    set terminal png size 1100,640 noenhanced font "sans,10" background "#ffffff"
  }
  set output "../scaling-time-per-step." . term
  reset
  set grid
  set key noenhanced
  set title "Time per step against the number of joints (points: measured, thin lines: fitted power law)"
  set xlabel "number of joints n"
  set ylabel "median time per step (us)"
  set logscale x 10
  set logscale y 10
  set key outside right top
  set xtics (3, 4, 8, 16, 32)
  set xrange [2.5:38.4]
  plot "scaling-time-per-step-hs-inertia-pinv.dat" using 1:2 with points lw 1.5 lc rgb '#1f77b4' dt 1 pt 7 ps 1 title "hs-inertia-pinv (p = 1.10)", \
       "scaling-time-per-step-hs-inertia-pinv.dat" using 1:3 with lines lw 1 lc rgb '#1f77b4' dt 2 notitle, \
       "scaling-time-per-step-hs-min-torque.dat" using 1:2 with points lw 1.5 lc rgb '#d62728' dt 1 pt 7 ps 1 title "hs-min-torque (p = 1.14)", \
       "scaling-time-per-step-hs-min-torque.dat" using 1:3 with lines lw 1 lc rgb '#d62728' dt 2 notitle, \
       "scaling-time-per-step-hs-min-torque-range.dat" using 1:2 with points lw 1.5 lc rgb '#2ca02c' dt 1 pt 7 ps 1 title "hs-min-torque-range (p = 1.30)", \
       "scaling-time-per-step-hs-min-torque-range.dat" using 1:3 with lines lw 1 lc rgb '#2ca02c' dt 2 notitle, \
       "scaling-time-per-step-hs-pinv.dat" using 1:2 with points lw 1.5 lc rgb '#ff7f0e' dt 1 pt 7 ps 1 title "hs-pinv (p = 0.93)", \
       "scaling-time-per-step-hs-pinv.dat" using 1:3 with lines lw 1 lc rgb '#ff7f0e' dt 2 notitle, \
       "scaling-time-per-step-ipopt-inf-local.dat" using 1:2 with points lw 1.5 lc rgb '#9467bd' dt 1 pt 7 ps 1 title "ipopt-inf-local (p = 0.71)", \
       "scaling-time-per-step-ipopt-inf-local.dat" using 1:3 with lines lw 1 lc rgb '#9467bd' dt 2 notitle, \
       "scaling-time-per-step-lp-inf-local.dat" using 1:2 with points lw 1.5 lc rgb '#8c564b' dt 1 pt 7 ps 1 title "lp-inf-local (p = 2.56)", \
       "scaling-time-per-step-lp-inf-local.dat" using 1:3 with lines lw 1 lc rgb '#8c564b' dt 2 notitle, \
       "scaling-time-per-step-nk-inv-inertia.dat" using 1:2 with points lw 1.5 lc rgb '#e377c2' dt 1 pt 7 ps 1 title "nk-inv-inertia (p = 1.10)", \
       "scaling-time-per-step-nk-inv-inertia.dat" using 1:3 with lines lw 1 lc rgb '#e377c2' dt 2 notitle, \
       "scaling-time-per-step-nlopt-inf-local.dat" using 1:2 with points lw 1.5 lc rgb '#7f7f7f' dt 1 pt 7 ps 1 title "nlopt-inf-local (p = 3.71)", \
       "scaling-time-per-step-nlopt-inf-local.dat" using 1:3 with lines lw 1 lc rgb '#7f7f7f' dt 2 notitle, \
       "scaling-time-per-step-tma.dat" using 1:2 with points lw 1.5 lc rgb '#bcbd22' dt 1 pt 7 ps 1 title "tma (p = 1.46)", \
       "scaling-time-per-step-tma.dat" using 1:3 with lines lw 1 lc rgb '#bcbd22' dt 2 notitle, \
       "scaling-time-per-step-weighted-pinv.dat" using 1:2 with points lw 1.5 lc rgb '#17becf' dt 1 pt 7 ps 1 title "weighted-pinv (p = 1.39)", \
       "scaling-time-per-step-weighted-pinv.dat" using 1:3 with lines lw 1 lc rgb '#17becf' dt 2 notitle
  unset output
}
