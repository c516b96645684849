// The printed values of Sadigh and Tahmasian's example (paper-3r), for the tables that set the
// suite's figures beside the paper's: the paper note and the report.
#pragma once

namespace rrb::paper {

inline constexpr const char* kProblem = "paper-3r";

// Table 1: eps and beta before and after each TMA modification at r = 0.23 (read from the paper's
// text, whose columns the extraction reversed: t, eps and beta before, eps and beta after).
struct Modification {
  double t, eps_before, beta_before, eps_after, beta_after;
};
inline constexpr Modification kTable1[] = {{0.000, 0.318, 0.449, 0.313, 0.214}, {0.025, 0.313, 0.219, 0.314, 0.205},
                                           {0.055, 0.315, 0.204, 0.314, 0.194}, {0.074, 0.314, 0.195, 0.314, 0.185},
                                           {0.089, 0.314, 0.187, 0.314, 0.176}, {0.104, 0.315, 0.180, 0.315, 0.169}};

// Table 2: band half-width r against the modification loop's steps and beta at the start point.
struct Start {
  double r;
  int steps;
  double beta;
};
inline constexpr Start kTable2[] = {{0.15, 28, 0.1646}, {0.20, 24, 0.1965}, {0.25, 21, 0.2234},
                                    {0.30, 17, 0.2624}, {0.35, 13, 0.3040}, {0.40, 9, 0.3476}};

}  // namespace rrb::paper
