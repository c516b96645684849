// The suite's command line, with this project's methods registered alongside the suite's.
#include "bench/cli.hpp"

int main(int argc, char** argv) { return rrb::rrbench_main(argc, argv); }
