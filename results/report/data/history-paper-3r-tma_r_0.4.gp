# history-paper-3r-tma_r_0.4: written by `rrbench report`; `gnuplot history-paper-3r-tma_r_0.4.gp` in this folder draws ../history-paper-3r-tma_r_0.4.svg and ../history-paper-3r-tma_r_0.4.png again.
do for [term in "svg png"] {
  reset
  set encoding utf8
  if (term eq "svg") {
    set terminal svg size 1200,860 noenhanced font "sans,11" background "#ffffff"
  } else {
    set terminal png size 1200,860 noenhanced font "sans,10" background "#ffffff"
  }
  set output "../history-paper-3r-tma_r_0.4." . term
  set multiplot layout 2,2 title "paper-3r / tma:r=0.4 (status ok)"
  reset
  set grid
  set key noenhanced
  set title "normalised torques (grey: the limits, +-1)"
  set xlabel "t (s)"
  set ylabel "tau'_i = tau_i / tau_max,i (1)"
  set offsets 0, 0, graph 0.05, graph 0.05
  plot "history-paper-3r-tma_r_0.4.dat" using 1:2 with lines lw 1.5 lc rgb '#1f77b4' dt 1 title "joint 1", \
       "history-paper-3r-tma_r_0.4.dat" using 1:3 with lines lw 1.5 lc rgb '#d62728' dt 1 title "joint 2", \
       "history-paper-3r-tma_r_0.4.dat" using 1:4 with lines lw 1.5 lc rgb '#2ca02c' dt 1 title "joint 3", \
       1 with lines lw 1 lc rgb '#888888' dt 2 notitle, \
       -1 with lines lw 1 lc rgb '#888888' dt 2 notitle
  reset
  set grid
  set key noenhanced
  set title "mean load eps and deviation index beta"
  set xlabel "t (s)"
  set ylabel "eps, beta (1)"
  set yrange [0:*]
  plot "history-paper-3r-tma_r_0.4.dat" using 1:5 with lines lw 1.5 lc rgb '#1f77b4' dt 1 title "eps", \
       "history-paper-3r-tma_r_0.4.dat" using 1:6 with lines lw 1.5 lc rgb '#d62728' dt 1 title "beta", \
       "history-paper-3r-tma_r_0.4-modifications.dat" using 1:3 with points pt 7 ps 0.4 lc rgb '#2ca02c' title "beta after a modification"
  reset
  set grid
  set key noenhanced
  set title "path error"
  set xlabel "t (s)"
  set ylabel "|f(q) - X_des| (m)"
  set logscale y 10
  plot "history-paper-3r-tma_r_0.4.dat" using 1:7 with lines lw 1.5 lc rgb '#1f77b4' dt 1 notitle
  reset
  set grid
  set key noenhanced
  set title "joint angles"
  set xlabel "t (s)"
  set ylabel "q_i (deg)"
  plot "history-paper-3r-tma_r_0.4.dat" using 1:9 with lines lw 1.5 lc rgb '#1f77b4' dt 1 title "joint 1", \
       "history-paper-3r-tma_r_0.4.dat" using 1:10 with lines lw 1.5 lc rgb '#d62728' dt 1 title "joint 2", \
       "history-paper-3r-tma_r_0.4.dat" using 1:11 with lines lw 1.5 lc rgb '#2ca02c' dt 1 title "joint 3"
  unset multiplot
  unset output
}
