# sweep-paper-3r-tma-r: written by `rrbench report`; `gnuplot sweep-paper-3r-tma-r.gp` in this folder draws ../sweep-paper-3r-tma-r.svg and ../sweep-paper-3r-tma-r.png again.
do for [term in "svg png"] {
  reset
  set encoding utf8
  if (term eq "svg") {
    set terminal svg size 1200,520 noenhanced font "sans,11" background "#ffffff"
  } else {
    set terminal png size 1200,520 noenhanced font "sans,10" background "#ffffff"
  }
  set output "../sweep-paper-3r-tma-r." . term
  set multiplot layout 1,2 title "paper-3r, tma over r (ok runs)"
  reset
  set grid
  set key noenhanced
  set title "max path error"
  set xlabel "r"
  set ylabel "max |f(q) - X_des| (m)"
  set logscale y 10
  plot "sweep-paper-3r-tma-r-0.dat" using 1:2 with linespoints lw 1.5 lc rgb '#1f77b4' dt 1 pt 7 title "tma"
  reset
  set grid
  set key noenhanced
  set title "mean deviation index beta"
  set xlabel "r"
  set ylabel "mean beta (1)"
  plot "sweep-paper-3r-tma-r-0.dat" using 1:3 with linespoints lw 1.5 lc rgb '#1f77b4' dt 1 pt 7 title "tma"
  unset multiplot
  unset output
}
