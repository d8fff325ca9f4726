#pragma once
// The command line (SPEC 7): mawpf gen | solve | validate | view | export.
// Kept in the library so that tests can drive it; apps/main.cpp only calls run().
#include <iosfwd>

namespace mawpf::cli {

// Exit codes: solve 0 solved / 1 not solved / 2 bad input; validate 0 valid /
// 1 invalid / 2 unreadable input; gen, view and export 0 / 2.
int run(int argc, char** argv);
int run(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace mawpf::cli
