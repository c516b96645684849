# profile-peak: written by `rrbench report`; `gnuplot profile-peak.gp` in this folder draws ../profile-peak.svg and ../profile-peak.png again.
do for [term in "svg png"] {
  reset
  set encoding utf8
  if (term eq "svg") {
    set terminal svg size 1100,600 noenhanced font "sans,11" background "#ffffff"
  } else {
    set terminal png size 1100,600 noenhanced font "sans,10" background "#ffffff"
  }
  set output "../profile-peak." . term
  reset
  set grid
  set key noenhanced
  set title "Performance profile: peak abs(tau')"
  set xlabel "tau: within this factor of the best peak abs(tau') (log2)"
  set ylabel "fraction of problems, rho(tau)"
  set logscale x 2
  set xrange [1:3001.32]
  set yrange [0:1.05]
  set key outside right top
  plot "profile-peak-hs-inertia-pinv.dat" using 1:2 with steps lw 1.5 lc rgb '#1f77b4' dt 1 title "hs-inertia-pinv", \
       "profile-peak-hs-min-torque.dat" using 1:2 with steps lw 1.5 lc rgb '#d62728' dt 1 title "hs-min-torque", \
       "profile-peak-hs-min-torque-range.dat" using 1:2 with steps lw 1.5 lc rgb '#2ca02c' dt 1 title "hs-min-torque-range", \
       "profile-peak-hs-pinv.dat" using 1:2 with steps lw 1.5 lc rgb '#ff7f0e' dt 1 title "hs-pinv", \
       "profile-peak-ipopt-inf-global.dat" using 1:2 with steps lw 1.5 lc rgb '#9467bd' dt 1 title "ipopt-inf-global", \
       "profile-peak-ipopt-inf-local.dat" using 1:2 with steps lw 1.5 lc rgb '#8c564b' dt 1 title "ipopt-inf-local", \
       "profile-peak-lp-inf-local.dat" using 1:2 with steps lw 1.5 lc rgb '#e377c2' dt 1 title "lp-inf-local", \
       "profile-peak-nk-inv-inertia.dat" using 1:2 with steps lw 1.5 lc rgb '#7f7f7f' dt 1 title "nk-inv-inertia", \
       "profile-peak-nlopt-inf-local.dat" using 1:2 with steps lw 1.5 lc rgb '#bcbd22' dt 1 title "nlopt-inf-local", \
       "profile-peak-tma.dat" using 1:2 with steps lw 1.5 lc rgb '#17becf' dt 1 title "tma", \
       "profile-peak-weighted-pinv.dat" using 1:2 with steps lw 1.5 lc rgb '#1f77b4' dt 2 title "weighted-pinv"
  unset output
}
