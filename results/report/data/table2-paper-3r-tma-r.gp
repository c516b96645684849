# table2-paper-3r-tma-r: written by `rrbench report`; `gnuplot table2-paper-3r-tma-r.gp` in this folder draws ../table2-paper-3r-tma-r.svg and ../table2-paper-3r-tma-r.png again.
do for [term in "svg png"] {
  reset
  set encoding utf8
  if (term eq "svg") {
    set terminal svg size 1200,520 noenhanced font "sans,11" background "#ffffff"
  } else {
    set terminal png size 1200,520 noenhanced font "sans,10" background "#ffffff"
  }
  set output "../table2-paper-3r-tma-r." . term
  set multiplot layout 1,2 title "paper-3r, tma: the first modification (at the start) against the band half-width r"
  reset
  set grid
  set key noenhanced
  set title "modification loop steps"
  set xlabel "band half-width r (1)"
  set ylabel "loop steps (iterations)"
  set yrange [0:*]
  plot "table2-paper-3r-tma-r-0.dat" using 1:2 with linespoints lw 1.5 lc rgb '#1f77b4' dt 1 pt 7 title "suite: tma", \
       "table2-paper-3r-tma-r-paper.dat" using 1:2 with linespoints lw 1.5 dt 2 pt 4 ps 1.2 lc rgb 'black' title "paper, Table 2"
  reset
  set grid
  set key noenhanced
  set title "beta after the modification"
  set xlabel "band half-width r (1)"
  set ylabel "beta after (1)"
  set yrange [0:*]
  plot "table2-paper-3r-tma-r-0.dat" using 1:3 with linespoints lw 1.5 lc rgb '#1f77b4' dt 1 pt 7 title "suite: tma", \
       "table2-paper-3r-tma-r-paper.dat" using 1:3 with linespoints lw 1.5 dt 2 pt 4 ps 1.2 lc rgb 'black' title "paper, Table 2"
  unset multiplot
  unset output
}
