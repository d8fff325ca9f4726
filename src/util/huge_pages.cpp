#include "mawpf/util/huge_pages.hpp"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#if defined(__linux__)
#include <unistd.h>
#endif

namespace mawpf {

namespace {
bool huge_pages_on_request_only() {
  std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  return std::getline(mode, line) && line.find("[madvise]") != std::string::npos;
}
}  // namespace

void reexec_with_huge_pages(char** argv) {
#if defined(__linux__) && defined(__GLIBC__)
  const char* opt_out = std::getenv("MAWPF_HUGE_PAGES");
  if (opt_out && std::strcmp(opt_out, "0") == 0) return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables && std::strstr(tunables, "glibc.malloc.hugetlb")) return;  // set (by us or the user)
  if (!huge_pages_on_request_only()) return;
  // One arena: the heaps of glibc's other arenas (one per thread) do not get
  // huge pages here, so every thread but the main one paid a fault per 4 KB
  // (docs/decisions.md, "One malloc arena"). Unless the user chose a number.
  std::string added = "glibc.malloc.hugetlb=1";
  if (!tunables || !std::strstr(tunables, "glibc.malloc.arena_max")) added += ":glibc.malloc.arena_max=1";
  const std::string value = tunables && *tunables ? std::string(tunables) + ":" + added : added;
  if (setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // The exec failed (no /proc, say): go on without huge pages.
#else
  (void)argv;
#endif
}

}  // namespace mawpf
