// The MCAP writer's file structure, byte by byte where the spec fixes it
// (magic, record framing, the footer's offsets); the readers' view of the
// same files is tested against @mcap/core (tests/bench/mcap/).
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <string>

#include "hilbench/common/mcap_writer.hpp"
#include "hilbench/testing/temp_dir.hpp"

namespace {

using hilbench::testing::slurp;
using hilbench::testing::TempDir;

std::uint64_t mcap_u64_at(const std::string& s, std::size_t at) {
    std::uint64_t v = 0;
    std::memcpy(&v, s.data() + at, 8);
    return v;
}

}  // namespace

TEST(McapWriter, FramingMagicAndFooterOffsets) {
    const TempDir dir("hil-mcap");
    const std::string path = dir.path + "/framing.mcap";
    std::string error;
    {
        auto w = hilbench::mcap::Writer::create(path, true, {}, error);
        ASSERT_TRUE(w) << error;
        const auto schema = w->add_schema("s", "jsonschema", "{}");
        EXPECT_EQ(schema, 1);  // schema ids start at 1 (0 = no schema)
        const auto ch = w->add_channel(schema, "/t", "json");
        for (int i = 0; i < 3; ++i) ASSERT_TRUE(w->write_message(ch, 1000u * i, 5, "{}", 2));
        ASSERT_TRUE(w->close());
        EXPECT_EQ(w->messages(), 3u);
    }
    const std::string f = slurp(path);
    const std::string magic("\x89MCAP0\r\n", 8);
    ASSERT_GT(f.size(), 16u + 9 + 20);
    EXPECT_EQ(f.substr(0, 8), magic);
    EXPECT_EQ(f.substr(f.size() - 8), magic);
    EXPECT_EQ(static_cast<unsigned char>(f[8]), 0x01);  // the Header record first
    // The footer: opcode 0x02, length 20, then summary_start and
    // summary_offset_start, each pointing at a record of the right kind.
    const std::size_t footer = f.size() - 8 - (1 + 8 + 20);
    EXPECT_EQ(static_cast<unsigned char>(f[footer]), 0x02);
    EXPECT_EQ(mcap_u64_at(f, footer + 1), 20u);
    const std::uint64_t summary_start = mcap_u64_at(f, footer + 9);
    const std::uint64_t offsets_start = mcap_u64_at(f, footer + 17);
    ASSERT_LT(summary_start, offsets_start);
    ASSERT_LT(offsets_start, footer);
    EXPECT_EQ(static_cast<unsigned char>(f[summary_start]), 0x03);  // Schema, the first summary group
    EXPECT_EQ(static_cast<unsigned char>(f[offsets_start]), 0x0E);  // Summary Offset
    // Just before the summary: the Data End record (opcode 0x0F, 4 bytes).
    EXPECT_EQ(static_cast<unsigned char>(f[summary_start - 13]), 0x0F);
    EXPECT_EQ(mcap_u64_at(f, summary_start - 12), 4u);
}

TEST(McapWriter, RefusesAnExistingFileUnlessAsked) {
    const TempDir dir("hil-mcap");
    const std::string path = dir.path + "/exists.mcap";
    { std::ofstream(path) << "keep"; }
    std::string error;
    EXPECT_FALSE(hilbench::mcap::Writer::create(path, false, {}, error));
    EXPECT_NE(error.find(path), std::string::npos);
    EXPECT_EQ(slurp(path), "keep");
}

// A message on a channel never added is refused, not written.
TEST(McapWriter, RefusesAMessageOnAnUnknownChannel) {
    const TempDir dir("hil-mcap");
    const std::string path = dir.path + "/unknown.mcap";
    std::string error;
    auto w = hilbench::mcap::Writer::create(path, true, {}, error);
    ASSERT_TRUE(w);
    EXPECT_FALSE(w->write_message(3, 0, 0, "{}", 2));
    EXPECT_FALSE(w->ok());
    EXPECT_EQ(w->messages(), 0u);
}

// Chunks close at their size bound: a killed writer keeps every chunk
// before the one in progress (the file grows a chunk at a time).
TEST(McapWriter, WritesAChunkWhenItIsFull) {
    const TempDir dir("hil-mcap");
    const std::string path = dir.path + "/chunks.mcap";
    std::string error;
    hilbench::mcap::WriterOptions o;
    o.chunk_bytes = 1000;
    auto w = hilbench::mcap::Writer::create(path, true, o, error);
    ASSERT_TRUE(w);
    const auto ch = w->add_channel(w->add_schema("s", "jsonschema", "{}"), "/t", "json");
    const std::uint64_t before = w->bytes_written();
    const std::string payload(100, 'x');
    int i = 0;
    while (w->bytes_written() == before) ASSERT_TRUE(w->write_message(ch, ++i, 0, payload.data(), payload.size()));
    EXPECT_EQ(i, 8);  // 8 records of 39 + 100 bytes pass 1000
    EXPECT_EQ(slurp(path).size(), w->bytes_written());
}
