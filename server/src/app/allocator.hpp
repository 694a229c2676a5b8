// glibc allocator settings for the commands that load a whole index.
#pragma once

namespace topomatch::cli {

/// For `serve` and `search`: unless GLIBC_TUNABLES already says how glibc's
/// malloc uses huge pages, re-executes this program once (same pid,
/// arguments and environment) with glibc.malloc.hugetlb=1 (heaps on
/// transparent huge pages) and glibc.malloc.top_pad=64 MiB (heaps grown in
/// steps large enough to hold whole huge pages). Loading a million models
/// then takes about a third of the time: most of it was page faults, one per
/// 4 KiB of the 3.6 GB the snapshot and graph take (docs/scaling.md). glibc
/// reads tunables only from the environment at start, hence the exec.
/// Returns when nothing is to be done (other commands, the second run, a
/// set-uid or file-capability process, a sanitizer build), the exec fails,
/// or not on glibc; GLIBC_TUNABLES=glibc.malloc.hugetlb=0 keeps glibc's
/// defaults.
void prefer_huge_page_heaps(int argc, char** argv);

}  // namespace topomatch::cli
