// Thin entry point: all behaviour lives in the library (src/cli_*.cpp).
#include "mawpf/cli/cli.hpp"

int main(int argc, char** argv) { return mawpf::cli::run(argc, argv); }
