#pragma once
// A small MCAP writer (https://mcap.dev/spec, major version 0): chunked,
// uncompressed, with message indexes, a summary section (schemas,
// channels, statistics, chunk and metadata indexes, summary offsets) and
// every CRC the format has (chunk, data section, summary), so that readers
// seek by time and check what they read.
//
// Durability: records go to the file with write(2) a chunk at a time. A
// process killed mid-run leaves the magic, the header, the schemas and
// channels and every chunk completed before the kill, each followed by its
// message indexes: streaming readers recover all of those; the footer and
// summary, and so the indexed readers' view, come only with close().
// flush_chunk() closes the chunk in progress early (the bench calls it at
// the end of each simulated second).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hilbench::mcap {

using KeyValues = std::vector<std::pair<std::string, std::string>>;

struct WriterOptions {
    std::size_t chunk_bytes = 512 * 1024;  // a chunk is closed once its records reach this size
    std::string profile;                   // the Header's profile ("" = none of the well-known ones)
    std::string library;                   // the Header's library field
};

class Writer {
public:
    // Creates the file (refuses an existing one unless overwrite) and
    // writes the magic and the header. nullptr and a message when it cannot.
    static std::unique_ptr<Writer> create(const std::string& path, bool overwrite, const WriterOptions& o,
                                          std::string& error);
    ~Writer();  // close()
    Writer(const Writer&) = delete;
    Writer& operator=(const Writer&) = delete;

    // A schema (ids from 1) and a channel on it (ids from 0); both go to the
    // data section at once (before any message on them) and to the summary.
    std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
    std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                              const KeyValues& metadata = {});
    // One message; its sequence number is the channel's count so far.
    // log_ns must not decrease within a channel for the index to be ordered
    // (the bench's simulated time does not).
    bool write_message(std::uint16_t channel, std::uint64_t log_ns, std::uint64_t publish_ns, const char* data,
                       std::size_t n);
    // A Metadata record (outside the chunks) and its index in the summary.
    bool write_metadata(std::string_view name, const KeyValues& kv);
    // Ends the chunk in progress (if it holds anything) and writes it.
    bool flush_chunk();
    // The last chunk, the data end, the summary, the footer and the magic.
    bool close();

    [[nodiscard]] std::uint64_t messages() const { return message_count_; }
    [[nodiscard]] std::uint64_t bytes_written() const { return offset_; }
    [[nodiscard]] const std::string& error() const { return error_; }
    [[nodiscard]] bool ok() const { return error_.empty(); }

private:
    struct IndexEntry {
        std::uint64_t log_ns, offset;
    };
    struct ChunkIndex {
        std::uint64_t start_ns, end_ns, offset, length, records_size;
        std::vector<std::pair<std::uint16_t, std::uint64_t>> index_offsets;
        std::uint64_t index_length;
    };
    struct MetadataIndex {
        std::uint64_t offset, length;
        std::string name;
    };

    Writer() = default;
    bool emit(const std::string& bytes);  // to the file, into the data CRC while the data section lasts
    bool emit_crc_known(const std::string& bytes, std::uint32_t crc);  // the same, the bytes' CRC-32 given
    static constexpr std::size_t kMaxRecordSlack = 64 * 1024;  // room past chunk_bytes for the message that crosses it
    bool fail(const std::string& what);
    // The summary's records (mcap spec: Statistics, Chunk Index, Metadata Index).
    [[nodiscard]] std::string statistics_record() const;
    [[nodiscard]] std::string index_records() const;
    [[nodiscard]] std::string metadata_index_records() const;

    int fd_ = -1;
    std::string path_;
    std::size_t chunk_bytes_ = 0;
    std::uint64_t offset_ = 0;     // bytes in the file
    std::uint32_t data_crc_ = 0;   // running CRC-32 of the data section
    std::string schemas_, channels_;  // their records, again for the summary
    std::uint16_t next_schema_ = 1;
    std::vector<std::uint64_t> channel_counts_;  // messages per channel
    std::string chunk_;            // the chunk in progress: its records
    std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
    bool chunk_has_messages_ = false;
    std::vector<std::vector<IndexEntry>> chunk_index_;  // per channel, this chunk
    std::vector<ChunkIndex> chunks_;
    std::vector<MetadataIndex> metadata_;
    std::uint64_t message_count_ = 0, start_ns_ = 0, end_ns_ = 0;
    bool closed_ = false;
    std::string error_;
};

}  // namespace hilbench::mcap
