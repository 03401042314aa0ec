#pragma once
// The build's parallel loops (Options::threads): a range cut into contiguous chunks, one thread
// each. Determinism is the callers' rule, not this file's: every chunk writes its own elements,
// and what chunks combine (a maximum, lists joined in chunk order) does not depend on where the
// cuts fall, so a field is bit-identical for any thread count (docs/method.md, "The parallel
// build and refits").

#include "common/buffer.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <span>
#include <thread>
#include <vector>

namespace bsnormal::detail {

/// Options::threads as a count: 0 means every hardware thread (1 where that is unknown).
inline unsigned resolveThreads(unsigned requested) {
    if (requested != 0) return requested;
    return std::max(1u, std::thread::hardware_concurrency());
}

/// Below this many items a chunk costs more to start than it saves.
inline constexpr std::size_t kParallelGrain = 4096;

/// How many chunks forEachChunk cuts `count` items into for `threads` threads (at least 1).
inline std::size_t chunkCount(unsigned threads, std::size_t count, std::size_t grain = kParallelGrain) {
    return std::max<std::size_t>(1, std::min<std::size_t>(threads, count / std::max<std::size_t>(grain, 1)));
}

/// The first item of chunk i of n over `count` items.
inline std::size_t chunkBegin(std::size_t count, std::size_t i, std::size_t n) { return count / n * i + std::min(i, count % n); }

/// Calls body(begin, end, chunk) for the chunkCount(threads, count, grain) chunks of [0, count),
/// chunk 0 on the calling thread, and returns when all are done. An exception thrown by a chunk
/// is rethrown here (the lowest chunk's) after every thread has joined.
template <class Body>
void forEachChunk(unsigned threads, std::size_t count, Body&& body, std::size_t grain = kParallelGrain) {
    const std::size_t n = chunkCount(threads, count, grain);
    if (n == 1) {
        body(std::size_t(0), count, std::size_t(0));
        return;
    }
    std::vector<std::exception_ptr> errors(n);
    auto run = [&](std::size_t i) {
        try {
            body(chunkBegin(count, i, n), chunkBegin(count, i + 1, n), i);
        } catch (...) {
            errors[i] = std::current_exception();
        }
    };
    std::vector<std::thread> pool;
    pool.reserve(n - 1);
    try {
        for (std::size_t i = 1; i < n; ++i) pool.emplace_back(run, i);
    } catch (...) {
        for (std::thread& t : pool) t.join();  // no thread may outlive what its chunk reads
        throw;
    }
    run(0);
    for (std::thread& t : pool) t.join();
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
}

/// Blocks per thread of forEachBlock: enough that a thread slowed down (by page faults its half
/// met and the other's did not, by faces that cost more, or by another process on its core)
/// leaves its remaining blocks to the others.
inline constexpr std::size_t kBlocksPerThread = 16;

/// How many blocks forEachBlock cuts `count` items into for `threads` threads (at least 1; 1
/// where forEachChunk would run one chunk).
inline std::size_t blockCount(unsigned threads, std::size_t count) {
    if (chunkCount(threads, count) == 1) return 1;
    return std::max<std::size_t>(1, std::min<std::size_t>(std::size_t(threads) * kBlocksPerThread, count / kParallelGrain));
}

/// Calls body(begin, end, block) for the blockCount(threads, count) contiguous blocks of
/// [0, count), numbered in order, on chunkCount(threads, count) threads (the calling one among
/// them) that each take the next block not yet taken until none is left. Which thread runs a
/// block depends on timing, so a body must not depend on it: it writes its own items, and what
/// blocks combine is combined in block order (a list per block). An exception thrown by a block
/// is rethrown here (the lowest block's) after every thread has joined.
template <class Body>
void forEachBlock(unsigned threads, std::size_t count, Body&& body) {
    const std::size_t blocks = blockCount(threads, count);
    if (blocks == 1) {
        body(std::size_t(0), count, std::size_t(0));
        return;
    }
    std::vector<std::exception_ptr> errors(blocks);
    std::atomic<std::size_t> next{0};
    forEachChunk(threads, count, [&](std::size_t, std::size_t, std::size_t) {
        for (std::size_t b = next.fetch_add(1, std::memory_order_relaxed); b < blocks;
             b = next.fetch_add(1, std::memory_order_relaxed)) {
            try {
                body(chunkBegin(count, b, blocks), chunkBegin(count, b + 1, blocks), b);
            } catch (...) {
                errors[b] = std::current_exception();
            }
        }
    });
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
}

/// `buffer` resized to `count` elements, each `value`, filled chunk by chunk: each page is first
/// touched by the thread that fills it.
template <class T>
void parallelFill(unsigned threads, Buffer<T>& buffer, std::size_t count, const T& value) {
    buffer.resize(count);  // default-initialized (Buffer): nothing written yet
    forEachChunk(threads, count, [&](std::size_t begin, std::size_t end, std::size_t) {
        std::fill(buffer.begin() + std::ptrdiff_t(begin), buffer.begin() + std::ptrdiff_t(end), value);
    });
}

/// The lowest i in [0, count) with bad(i), or count if there is none: the same answer for any
/// thread count (validation names the lowest culprit).
template <class Bad>
std::size_t findFirst(unsigned threads, std::size_t count, Bad&& bad) {
    std::vector<std::size_t> first(chunkCount(threads, count), count);
    forEachChunk(threads, count, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
        for (std::size_t i = begin; i < end; ++i)
            if (bad(i)) {
                first[chunk] = i;
                return;
            }
    });
    return *std::min_element(first.begin(), first.end());
}

/// The largest absolute component of vector(i) over i in [0, count), as a double, chunk by chunk:
/// a maximum does not depend on where the chunks are cut. 0 for no items. The meshes' int16 and
/// int8 scales (BSpline's edge details, Cubic's edge controls) and step 6b's allowance for the
/// int16 rounding come from it.
template <class Vector>
double largestComponent(unsigned threads, std::size_t count, Vector&& vector) {
    Buffer<double> largest(chunkCount(threads, count), 0.0);
    forEachChunk(threads, count, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
        double most = 0.0;  // a local: the chunks' slots share a cache line
        for (std::size_t i = begin; i < end; ++i) {
            const auto v = vector(i);
            for (int k = 0; k < 3; ++k) most = std::max(most, std::abs(double(v[k])));
        }
        largest[chunk] = most;
    });
    return *std::max_element(largest.begin(), largest.end());
}

/// For each chunk of forEachChunk(threads, count, ...), how many i before it have kept(i); one
/// more entry, the last, is the total. With it each chunk places or numbers its kept items as a
/// single pass over [0, count) would, whatever the thread count.
template <class Kept>
Buffer<std::uint32_t> keptBeforeChunks(unsigned threads, std::size_t count, Kept&& kept) {
    Buffer<std::uint32_t> before(chunkCount(threads, count) + 1, 0);
    forEachChunk(threads, count, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
        std::uint32_t n = 0;
        for (std::size_t i = begin; i < end; ++i) n += kept(i) ? 1u : 0u;
        before[chunk + 1] = n;
    });
    for (std::size_t i = 1; i < before.size(); ++i) before[i] += before[i - 1];
    return before;
}

/// Stable counting sort of the items item(i), i in [0, count), by key(item) in [0, keyCount),
/// chunk by chunk: each chunk counts its keys, the counts are summed key by key in chunk order,
/// and each chunk scatters its items to their places, so the result (items grouped by key, in
/// their input order within a key) is the one sequential sort's. `start`, if given, receives the
/// first position of each key (keyCount + 1 entries).
template <class Item, class Key>
Buffer<std::uint32_t> stableCountingSort(unsigned threads, std::size_t count, Item item, std::size_t keyCount,
                                         Key key, Buffer<std::uint32_t>* start = nullptr) {
    // Each chunk holds a count per key: a few chunks only, so that this stays O(V) in memory.
    const unsigned sortThreads = std::min(threads, 8u);
    const std::size_t n = chunkCount(sortThreads, count);
    std::vector<Buffer<std::uint32_t>> offset(n);
    forEachChunk(sortThreads, count, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
        Buffer<std::uint32_t>& counts = offset[chunk];
        counts.assign(keyCount, 0);
        for (std::size_t i = begin; i < end; ++i) ++counts[key(item(i))];
    });
    // The counts summed key by key in chunk order, itself over ranges of keys: each range sums its
    // keys' counts, the ranges' totals are summed in order, and each range turns its counts into
    // places from its total's start (integer sums: the sequential loop's places).
    if (start) start->resize(keyCount + 1);
    const std::size_t ranges = chunkCount(threads, keyCount);
    Buffer<std::uint32_t> before(ranges + 1, 0);
    forEachChunk(threads, keyCount, [&](std::size_t begin, std::size_t end, std::size_t range) {
        std::uint32_t total = 0;
        for (std::size_t k = begin; k < end; ++k)
            for (std::size_t chunk = 0; chunk < n; ++chunk) total += offset[chunk][k];
        before[range + 1] = total;
    });
    for (std::size_t i = 1; i <= ranges; ++i) before[i] += before[i - 1];
    forEachChunk(threads, keyCount, [&](std::size_t begin, std::size_t end, std::size_t range) {
        std::uint32_t running = before[range];
        for (std::size_t k = begin; k < end; ++k) {
            if (start) (*start)[k] = running;
            for (std::size_t chunk = 0; chunk < n; ++chunk) {
                const std::uint32_t c = offset[chunk][k];
                offset[chunk][k] = running;
                running += c;
            }
        }
    });
    if (start) (*start)[keyCount] = before[ranges];
    Buffer<std::uint32_t> sorted(count);
    forEachChunk(sortThreads, count, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
        Buffer<std::uint32_t>& next = offset[chunk];
        for (std::size_t i = begin; i < end; ++i) {
            const std::uint32_t x = item(i);
            sorted[next[key(x)]++] = x;
        }
    });
    return sorted;
}

/// stableCountingSort of a list of items.
template <class Key>
Buffer<std::uint32_t> stableCountingSort(unsigned threads, std::span<const std::uint32_t> items,
                                         std::size_t keyCount, Key key, Buffer<std::uint32_t>* start = nullptr) {
    return stableCountingSort(threads, items.size(), [items](std::size_t i) { return items[i]; }, keyCount, key, start);
}

/// The indices 0 .. count - 1 grouped by key(index) in [0, keyCount), increasing within a group;
/// group k is sorted[start[k]] .. sorted[start[k + 1] - 1].
template <class Key>
Buffer<std::uint32_t> groupByKey(unsigned threads, std::size_t count, std::size_t keyCount, Key key,
                                 Buffer<std::uint32_t>& start) {
    return stableCountingSort(threads, count, [](std::size_t i) { return static_cast<std::uint32_t>(i); }, keyCount, key,
                              &start);
}

}  // namespace bsnormal::detail
