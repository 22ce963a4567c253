// Process-wide memory settings for programs that hold large meshes.
#pragma once

namespace meshprep {

/// Call first thing in main(). Large arrays then come from huge pages where
/// the kernel allows them (THP in "madvise" mode: glibc's
/// glibc.malloc.hugetlb=1 tunable, which must be set before the process
/// starts, so this re-executes the program once with it set) and stay
/// mapped when freed: far fewer page faults for large meshes
/// (docs/architecture.md). Does nothing (and returns) when PANOPREP_PLAIN_PAGES is set, or when the
/// re-execution fails.
void use_large_pages(char** argv);

/// This process's peak resident memory so far, MB (VmHWM; 0 where the
/// kernel does not say). Of this program image: a re-execution starts anew,
/// and so does nothing inherited from a parent at fork (which getrusage and
/// wait4 count).
double peak_memory_mb();

/// Memory the kernel says new work can take without swapping, MB
/// (MemAvailable of /proc/meminfo; 0 where it does not say).
double available_memory_mb();

}  // namespace meshprep
