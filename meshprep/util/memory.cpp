#include "meshprep/util/memory.h"

#include <malloc.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>

namespace meshprep {

void use_large_pages(char** argv) {
  // Freed arrays stay in the heap for the next one instead of going back to
  // the kernel (and faulting in again, page by page).
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
  if (std::getenv("PANOPREP_PLAIN_PAGES") || std::getenv("PANOPREP_LARGE_PAGES_SET")) return;
  const char* old = std::getenv("GLIBC_TUNABLES");
  if (old && std::strstr(old, "glibc.malloc.hugetlb")) return;  // the user chose
  std::string tunables = old && *old ? std::string(old) + ":glibc.malloc.hugetlb=1" : "glibc.malloc.hugetlb=1";
  setenv("GLIBC_TUNABLES", tunables.c_str(), 1);
  setenv("PANOPREP_LARGE_PAGES_SET", "1", 1);  // once: never a loop
  execv("/proc/self/exe", argv);
  // Only reached when exec failed: carry on with ordinary pages.
  if (old)
    setenv("GLIBC_TUNABLES", old, 1);
  else
    unsetenv("GLIBC_TUNABLES");
}

namespace {
/// The value in kB of the line "KEY: N kB" of a /proc file, in MB (0: none).
double proc_mb(const char* file, const char* key) {
  std::FILE* f = std::fopen(file, "r");
  if (!f) return 0;
  char line[256];
  double kb = 0;
  const std::size_t n = std::strlen(key);
  while (std::fgets(line, sizeof line, f))
    if (std::strncmp(line, key, n) == 0 && line[n] == ':' && std::sscanf(line + n + 1, "%lf", &kb) == 1) break;
  std::fclose(f);
  return kb / 1024.0;
}
}  // namespace

double peak_memory_mb() { return proc_mb("/proc/self/status", "VmHWM"); }

double available_memory_mb() { return proc_mb("/proc/meminfo", "MemAvailable"); }

}  // namespace meshprep
