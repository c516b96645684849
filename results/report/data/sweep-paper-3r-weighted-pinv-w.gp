# sweep-paper-3r-weighted-pinv-w: written by `rrbench report`; `gnuplot sweep-paper-3r-weighted-pinv-w.gp` in this folder draws ../sweep-paper-3r-weighted-pinv-w.svg and ../sweep-paper-3r-weighted-pinv-w.png again.
do for [term in "svg png"] {
  reset
  set encoding utf8
  if (term eq "svg") {
    set terminal svg size 1200,520 noenhanced font "sans,11" background "#ffffff"
  } else {
    set terminal png size 1200,520 noenhanced font "sans,10" background "#ffffff"
  }
  set output "../sweep-paper-3r-weighted-pinv-w." . term
  set multiplot layout 1,2 title "paper-3r, weighted-pinv over w (ok runs)"
  reset
  set grid
  set key noenhanced
  set title "max path error"
  set xlabel "w (log scale)"
  set ylabel "max |f(q) - X_des| (m)"
  set logscale x 10
  set logscale y 10
  plot "sweep-paper-3r-weighted-pinv-w-0.dat" using 1:2 with linespoints lw 1.5 lc rgb '#1f77b4' dt 1 pt 7 title "weighted-pinv"
  reset
  set grid
  set key noenhanced
  set title "mean deviation index beta"
  set xlabel "w (log scale)"
  set ylabel "mean beta (1)"
  set logscale x 10
  plot "sweep-paper-3r-weighted-pinv-w-0.dat" using 1:3 with linespoints lw 1.5 lc rgb '#1f77b4' dt 1 pt 7 title "weighted-pinv"
  unset multiplot
  unset output
}
