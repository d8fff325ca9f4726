#pragma once
// Transparent huge pages for the heap. On the project's VMs a first touch of a
// 4 KB page costs about 20 us, and the planner touches hundreds of MB of fresh
// memory (distance tables, candidate paths): with glibc's malloc backed by
// 2 MB pages, LaCAM at 1,000 agents on warehouse-20-40-10-2-2 ran 6.2 s
// instead of 9.8 s (docs/decisions.md, "Huge pages"). glibc reads the switch
// (the tunable glibc.malloc.hugetlb) only at program start, hence a re-exec.
namespace mawpf {

// Re-executes the running program once with GLIBC_TUNABLES extended by
// glibc.malloc.hugetlb=1 (and glibc.malloc.arena_max=1: the heaps of further
// arenas get no huge pages) when the kernel gives huge pages on request only
// (transparent_hugepage "madvise" mode), the tunable is not set yet and
// MAWPF_HUGE_PAGES is not "0". Returns when nothing is to be done or the
// exec failed (the run then goes on with normal pages).
void reexec_with_huge_pages(char** argv);

}  // namespace mawpf
