// The rrbench command line as a function, so that a project with methods of its own can run the
// same suites through its own executable: link rrbench::bench, register the methods, and call
// rrbench_main from main.
#pragma once

namespace rrb {

int rrbench_main(int argc, char** argv);

}  // namespace rrb
