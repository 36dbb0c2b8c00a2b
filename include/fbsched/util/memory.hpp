#pragma once
// Large arrays that are filled once and read in passes (a survey's visit columns): asking the kernel for
// transparent huge pages before they are first touched. On this kind of virtual machine a 4 KiB page
// fault costs microseconds, and the first touch of a ten-year survey's 300 MB of columns was a tenth of
// `fbsched metrics` (issue 29).
#include <cstddef>
#include <vector>

namespace fbsched::util {

// madvise(MADV_HUGEPAGE) over the whole 2 MiB pages inside [data, data + bytes); a hint, so a kernel
// without transparent huge pages (or a range too small to hold one) changes nothing.
void advise_huge_pages(void* data, std::size_t bytes);

// v.reserve(n), with the new storage advised as above before anything is written to it.
template <typename T>
void reserve_huge(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

}  // namespace fbsched::util
