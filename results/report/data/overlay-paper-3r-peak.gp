# overlay-paper-3r-peak: written by `rrbench report`; `gnuplot overlay-paper-3r-peak.gp` in this folder draws ../overlay-paper-3r-peak.svg and ../overlay-paper-3r-peak.png again.
do for [term in "svg png"] {
  reset
  set encoding utf8
  if (term eq "svg") {
    set terminal svg size 1100,600 noenhanced font "sans,11" background "#ffffff"
  } else {
    set terminal png size 1100,600 noenhanced font "sans,10" background "#ffffff"
  }
  set output "../overlay-paper-3r-peak." . term
  reset
  set grid
  set key noenhanced
  set title "paper-3r: peak normalised torque max_i |tau'_i| for every method"
  set xlabel "t (s)"
  set ylabel "max_i |tau'_i| (1, log scale)"
  set logscale y 10
  set key outside right top
  plot "history-paper-3r-hs-inertia-pinv.dat" using 1:8 with lines lw 1.5 lc rgb '#1f77b4' dt 1 title "hs-inertia-pinv", \
       "history-paper-3r-hs-min-torque.dat" using 1:8 with lines lw 1.5 lc rgb '#d62728' dt 1 title "hs-min-torque", \
       "history-paper-3r-hs-min-torque-range.dat" using 1:8 with lines lw 1.5 lc rgb '#2ca02c' dt 1 title "hs-min-torque-range", \
       "history-paper-3r-hs-pinv.dat" using 1:8 with lines lw 1.5 lc rgb '#ff7f0e' dt 1 title "hs-pinv", \
       "history-paper-3r-ipopt-inf-global.dat" using 1:8 with lines lw 1.5 lc rgb '#9467bd' dt 1 title "ipopt-inf-global (whole path)", \
       "history-paper-3r-ipopt-inf-local.dat" using 1:8 with lines lw 1.5 lc rgb '#8c564b' dt 1 title "ipopt-inf-local", \
       "history-paper-3r-lp-inf-local.dat" using 1:8 with lines lw 1.5 lc rgb '#e377c2' dt 1 title "lp-inf-local", \
       "history-paper-3r-nk-inv-inertia.dat" using 1:8 with lines lw 1.5 lc rgb '#7f7f7f' dt 1 title "nk-inv-inertia", \
       "history-paper-3r-nlopt-inf-local.dat" using 1:8 with lines lw 1.5 lc rgb '#bcbd22' dt 1 title "nlopt-inf-local", \
       "history-paper-3r-tma.dat" using 1:8 with lines lw 1.5 lc rgb '#17becf' dt 1 title "tma", \
       "history-paper-3r-weighted-pinv.dat" using 1:8 with linespoints lw 1.5 lc rgb '#1f77b4' dt 2 pt 4 ps 1 pi 74 title "weighted-pinv"
  unset output
}
