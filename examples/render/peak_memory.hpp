#pragma once
// The process's peak resident memory, as the seed paper's Table 2 compares it.

namespace bsn_render {

/// VmHWM ("high water mark" of the resident set) from /proc/self/status, in MiB; -1 where the
/// file or the field is missing (not Linux).
double peakMemoryMiB();

}  // namespace bsn_render
