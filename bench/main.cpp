#include "bench/cli.hpp"

int main(int argc, char** argv) { return rrb::rrbench_main(argc, argv); }
