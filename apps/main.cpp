// Thin entry point: all behaviour lives in the library (src/cli_*.cpp).
#include "mawpf/cli/cli.hpp"
#include "mawpf/util/huge_pages.hpp"

int main(int argc, char** argv) {
  mawpf::reexec_with_huge_pages(argv);
  return mawpf::cli::run(argc, argv);
}
