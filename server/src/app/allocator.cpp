#include "allocator.hpp"

#include <cstdlib>
#include <string>
#include <string_view>

#if defined(__linux__) && defined(__GLIBC__)
#include <sys/auxv.h>
#include <unistd.h>
#endif

namespace topomatch::cli {

void prefer_huge_page_heaps(int argc, char** argv) {
#if defined(__linux__) && defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
  // Set in the environment of the exec below: this process is the second
  // run, whatever glibc made of GLIBC_TUNABLES (it drops tunables from it in
  // set-uid or file-capability processes, which could otherwise loop).
  constexpr const char* marker = "TOPOMATCH_REEXECUTED";
  if (std::getenv(marker)) {
    unsetenv(marker);
    return;
  }
  if (getauxval(AT_SECURE) != 0) return;  // glibc ignores tunables there anyway
  // The first argument that is not an option names the command.
  std::string_view command;
  for (int i = 1; i < argc && command.empty(); ++i)
    if (argv[i][0] != '-') command = argv[i];
  if (command != "serve" && command != "search") return;
  const char* set = std::getenv("GLIBC_TUNABLES");
  std::string tunables = set ? set : "";
  if (tunables.find("glibc.malloc.hugetlb") != std::string::npos) return;  // the user decided
  const std::string before = tunables;
  if (!tunables.empty()) tunables += ':';
  tunables += "glibc.malloc.hugetlb=1:glibc.malloc.top_pad=67108864";
  if (setenv("GLIBC_TUNABLES", tunables.c_str(), 1) != 0 || setenv(marker, "1", 1) != 0) return;
  execv("/proc/self/exe", argv);
  // Still here: the exec failed. Run on with glibc's defaults.
  unsetenv(marker);
  if (set)
    setenv("GLIBC_TUNABLES", before.c_str(), 1);
  else
    unsetenv("GLIBC_TUNABLES");
#else
  (void)argc;
  (void)argv;
#endif
}

}  // namespace topomatch::cli
