// forEachBlock (src/common/parallel.hpp): the blocks that the Cubic build's costliest loops take
// in turn. Their fields' bit-identity for any thread count is tests/api/parallel_build_test.cpp's;
// here the blocks themselves: each item once, contiguous blocks numbered in order, one block for
// small counts and one thread, and the lowest block's exception.

#include "common/parallel.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

using namespace bsnormal::detail;

TEST_CASE("forEachBlock: every item once, in contiguous blocks numbered in order, for 1 to 8 threads", "[parallel]") {
    for (const std::size_t count : {std::size_t(0), std::size_t(1), kParallelGrain * 2 - 1, kParallelGrain * 2,
                                    std::size_t(1000003)}) {
        for (const unsigned threads : {1u, 2u, 3u, 8u}) {
            const std::size_t blocks = blockCount(threads, count);
            CAPTURE(count, threads, blocks);
            CHECK(blocks >= 1);
            CHECK(blocks <= std::max<std::size_t>(1, threads * kBlocksPerThread));
            if (chunkCount(threads, count) == 1) CHECK(blocks == 1);
            std::vector<std::atomic<int>> seen(count);
            std::vector<std::size_t> begins(blocks, count + 1), ends(blocks, count + 1);
            std::atomic<std::size_t> calls{0}, outOfRange{0};  // Catch2's checks are for the test's thread only
            forEachBlock(threads, count, [&](std::size_t begin, std::size_t end, std::size_t block) {
                ++calls;
                if (block >= blocks) {
                    ++outOfRange;
                    return;
                }
                begins[block] = begin;
                ends[block] = end;
                for (std::size_t i = begin; i < end; ++i) seen[i].fetch_add(1);
            });
            CHECK(calls == blocks);
            REQUIRE(outOfRange == 0);
            for (std::size_t b = 0; b < blocks; ++b) {
                CHECK(begins[b] == (b == 0 ? 0 : ends[b - 1]));
                CHECK(begins[b] < ends[b] + (count == 0 ? 1 : 0));  // non-empty, but for no items
            }
            CHECK(ends[blocks - 1] == count);
            std::size_t once = 0;
            for (const std::atomic<int>& s : seen) once += s.load() == 1 ? 1 : 0;
            CHECK(once == count);
        }
    }
}

TEST_CASE("forEachBlock: a block's exception is rethrown after all blocks ran, the lowest block's", "[parallel]") {
    const std::size_t count = kParallelGrain * 64;
    for (const unsigned threads : {1u, 2u, 4u}) {
        CAPTURE(threads);
        const std::size_t blocks = blockCount(threads, count);
        std::atomic<std::size_t> ran{0};
        auto body = [&](std::size_t, std::size_t, std::size_t block) {
            ++ran;
            if (block == blocks - 1 || block == blocks / 2) throw std::runtime_error("block " + std::to_string(block));
        };
        try {
            forEachBlock(threads, count, body);
            FAIL("no exception");
        } catch (const std::runtime_error& e) {
            CHECK(std::string(e.what()) == "block " + std::to_string(blocks / 2));
        }
        CHECK(ran == blocks);
    }
}
