#include "hilbench/common/mcap_writer.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <bit>
#include <cerrno>
#include <cstring>
#include <tuple>

namespace hilbench::mcap {

namespace {

// Record opcodes (spec "Records").
enum Op : std::uint8_t {
    kHeader = 0x01,
    kFooter = 0x02,
    kSchema = 0x03,
    kChannel = 0x04,
    kMessage = 0x05,
    kChunk = 0x06,
    kMessageIndex = 0x07,
    kChunkIndex = 0x08,
    kStatistics = 0x0B,
    kMetadata = 0x0C,
    kMetadataIndex = 0x0D,
    kSummaryOffset = 0x0E,
    kDataEnd = 0x0F,
};

constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};

// Little-endian serialisation (spec "Serialization"); the machines the
// bench runs on are little-endian, so a value's bytes are its encoding.
static_assert(std::endian::native == std::endian::little, "MCAP integers are little-endian");
template <typename T>
void put_le(std::string& s, T v) {
    char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    s.append(b, sizeof v);
}
void put_u8(std::string& s, std::uint8_t v) { s.push_back(static_cast<char>(v)); }
void put_u16(std::string& s, std::uint16_t v) { put_le(s, v); }
void put_u32(std::string& s, std::uint32_t v) { put_le(s, v); }
void put_u64(std::string& s, std::uint64_t v) { put_le(s, v); }
void put_str(std::string& s, std::string_view v) {
    put_u32(s, static_cast<std::uint32_t>(v.size()));
    s.append(v);
}
void put_map(std::string& s, const KeyValues& kv) {
    std::string body;
    for (const auto& [k, v] : kv) {
        put_str(body, k);
        put_str(body, v);
    }
    put_str(s, body);  // a map is its entries behind a uint32 byte length
}
// A record: opcode, uint64 content length, content.
void put_record(std::string& s, Op op, const std::string& content) {
    put_u8(s, op);
    put_u64(s, content.size());
    s.append(content);
}

std::uint32_t crc32_of(std::uint32_t crc, const std::string& s) {
    return static_cast<std::uint32_t>(
        ::crc32(crc, reinterpret_cast<const Bytef*>(s.data()), static_cast<uInt>(s.size())));
}

}  // namespace

std::unique_ptr<Writer> Writer::create(const std::string& path, bool overwrite, const WriterOptions& o,
                                       std::string& error) {
    const int flags = O_WRONLY | O_CREAT | O_CLOEXEC | (overwrite ? O_TRUNC : O_EXCL);
    const int fd = ::open(path.c_str(), flags, 0644);
    if (fd < 0) {
        error = path + ": " + std::strerror(errno);
        return nullptr;
    }
    std::unique_ptr<Writer> w(new Writer());
    w->fd_ = fd;
    w->path_ = path;
    w->chunk_bytes_ = o.chunk_bytes;
    w->chunk_.reserve(o.chunk_bytes + kMaxRecordSlack);  // once: clear() keeps the capacity
    std::string head(kMagic, sizeof kMagic);
    std::string header;
    put_str(header, o.profile);
    put_str(header, o.library);
    put_record(head, kHeader, header);
    if (!w->emit(head)) {
        error = w->error_;
        return nullptr;
    }
    return w;
}

Writer::~Writer() { close(); }

bool Writer::fail(const std::string& what) {
    if (error_.empty()) error_ = path_ + ": " + what;
    return false;
}

bool Writer::emit(const std::string& bytes) { return emit_crc_known(bytes, crc32_of(0, bytes)); }

bool Writer::emit_crc_known(const std::string& bytes, std::uint32_t crc) {
    if (!error_.empty()) return false;
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return fail(std::string("write: ") + std::strerror(n < 0 ? errno : EIO));
        done += static_cast<std::size_t>(n);
    }
    // The data section's CRC from the pieces' own: one pass over the bytes.
    data_crc_ = static_cast<std::uint32_t>(::crc32_combine(data_crc_, crc, static_cast<z_off_t>(bytes.size())));
    offset_ += bytes.size();
    return true;
}

std::uint16_t Writer::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
    const std::uint16_t id = next_schema_++;
    std::string c;
    put_u16(c, id);
    put_str(c, name);
    put_str(c, encoding);
    put_str(c, data);
    std::string rec;
    put_record(rec, kSchema, c);
    schemas_ += rec;
    emit(rec);
    return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                                  const KeyValues& metadata) {
    const auto id = static_cast<std::uint16_t>(channel_counts_.size());
    channel_counts_.push_back(0);
    chunk_index_.emplace_back();
    std::string c;
    put_u16(c, id);
    put_u16(c, schema_id);
    put_str(c, topic);
    put_str(c, message_encoding);
    put_map(c, metadata);
    std::string rec;
    put_record(rec, kChannel, c);
    channels_ += rec;
    emit(rec);
    return id;
}

bool Writer::write_message(std::uint16_t channel, std::uint64_t log_ns, std::uint64_t publish_ns, const char* data,
                           std::size_t n) {
    if (closed_ || channel >= channel_counts_.size()) return fail("message on a channel that was never added");
    // The index entry's offset is relative to the chunk's uncompressed records.
    chunk_index_[channel].push_back({log_ns, chunk_.size()});
    // opcode, content length, channel, sequence, log time, publish time: 39 bytes.
    char h[1 + 8 + 2 + 4 + 8 + 8];
    const std::uint64_t len = 2 + 4 + 8 + 8 + n;
    const auto seq = static_cast<std::uint32_t>(channel_counts_[channel]++);
    h[0] = static_cast<char>(kMessage);
    std::memcpy(h + 1, &len, 8);
    std::memcpy(h + 9, &channel, 2);
    std::memcpy(h + 11, &seq, 4);
    std::memcpy(h + 15, &log_ns, 8);
    std::memcpy(h + 23, &publish_ns, 8);
    chunk_.append(h, sizeof h);
    chunk_.append(data, n);
    if (!chunk_has_messages_ || log_ns < chunk_start_ns_) chunk_start_ns_ = log_ns;
    if (!chunk_has_messages_ || log_ns > chunk_end_ns_) chunk_end_ns_ = log_ns;
    if (message_count_ == 0 || log_ns < start_ns_) start_ns_ = log_ns;
    if (message_count_ == 0 || log_ns > end_ns_) end_ns_ = log_ns;
    chunk_has_messages_ = true;
    ++message_count_;
    return chunk_.size() < chunk_bytes_ || flush_chunk();
}

bool Writer::flush_chunk() {
    if (chunk_.empty()) return ok();
    const std::uint32_t records_crc = crc32_of(0, chunk_);
    // The Chunk record's fields before its records (which are written from
    // chunk_ itself, not copied).
    std::string head;
    const std::uint64_t fields = 8 + 8 + 8 + 4 + 4 + 8;  // the times, sizes, CRC, empty compression, records length
    put_u8(head, kChunk);
    put_u64(head, fields + chunk_.size());
    put_u64(head, chunk_start_ns_);
    put_u64(head, chunk_end_ns_);
    put_u64(head, chunk_.size());
    put_u32(head, records_crc);
    put_str(head, "");  // no compression
    put_u64(head, chunk_.size());
    ChunkIndex ci{chunk_start_ns_, chunk_end_ns_, offset_, head.size() + chunk_.size(), chunk_.size(), {}, 0};
    // The chunk's message indexes follow it, one per channel it holds.
    std::string tail;
    for (std::size_t ch = 0; ch < chunk_index_.size(); ++ch) {
        auto& entries = chunk_index_[ch];
        if (entries.empty()) continue;
        ci.index_offsets.emplace_back(static_cast<std::uint16_t>(ch), offset_ + ci.length + tail.size());
        std::string mi;
        put_u16(mi, static_cast<std::uint16_t>(ch));
        put_u32(mi, static_cast<std::uint32_t>(entries.size() * 16));
        for (const IndexEntry& e : entries) {
            put_u64(mi, e.log_ns);
            put_u64(mi, e.offset);
        }
        put_record(tail, kMessageIndex, mi);
        entries.clear();
    }
    ci.index_length = tail.size();
    const bool written = emit(head) && emit_crc_known(chunk_, records_crc) && emit(tail);
    chunk_.clear();
    chunk_has_messages_ = false;
    if (!written) return false;
    chunks_.push_back(std::move(ci));
    return true;
}

bool Writer::write_metadata(std::string_view name, const KeyValues& kv) {
    if (closed_) return fail("metadata after close");
    if (!flush_chunk()) return false;  // metadata records live outside chunks
    std::string c;
    put_str(c, name);
    put_map(c, kv);
    std::string rec;
    put_record(rec, kMetadata, c);
    metadata_.push_back({offset_, rec.size(), std::string(name)});
    return emit(rec);
}

std::string Writer::statistics_record() const {
    std::string c;
    put_u64(c, message_count_);
    put_u16(c, static_cast<std::uint16_t>(next_schema_ - 1));
    put_u32(c, static_cast<std::uint32_t>(channel_counts_.size()));
    put_u32(c, 0);  // attachments
    put_u32(c, static_cast<std::uint32_t>(metadata_.size()));
    put_u32(c, static_cast<std::uint32_t>(chunks_.size()));
    put_u64(c, message_count_ > 0 ? start_ns_ : 0);
    put_u64(c, message_count_ > 0 ? end_ns_ : 0);
    std::string counts;
    for (std::size_t ch = 0; ch < channel_counts_.size(); ++ch) {
        put_u16(counts, static_cast<std::uint16_t>(ch));
        put_u64(counts, channel_counts_[ch]);
    }
    put_str(c, counts);
    std::string rec;
    put_record(rec, kStatistics, c);
    return rec;
}

std::string Writer::index_records() const {
    std::string out;
    for (const ChunkIndex& ci : chunks_) {
        std::string c;
        put_u64(c, ci.start_ns);
        put_u64(c, ci.end_ns);
        put_u64(c, ci.offset);
        put_u64(c, ci.length);
        std::string offsets;
        for (const auto& [ch, off] : ci.index_offsets) {
            put_u16(offsets, ch);
            put_u64(offsets, off);
        }
        put_str(c, offsets);
        put_u64(c, ci.index_length);
        put_str(c, "");
        put_u64(c, ci.records_size);  // compressed = uncompressed: no compression
        put_u64(c, ci.records_size);
        put_record(out, kChunkIndex, c);
    }
    return out;
}

std::string Writer::metadata_index_records() const {
    std::string out;
    for (const MetadataIndex& m : metadata_) {
        std::string c;
        put_u64(c, m.offset);
        put_u64(c, m.length);
        put_str(c, m.name);
        put_record(out, kMetadataIndex, c);
    }
    return out;
}

bool Writer::close() {
    if (closed_) return ok();
    closed_ = true;
    if (fd_ < 0) return ok();
    flush_chunk();
    std::string end;
    std::string de;
    put_u32(de, data_crc_);  // everything before the Data End record
    put_record(end, kDataEnd, de);
    emit(end);

    // The summary, grouped by opcode, each group's place in a Summary Offset.
    const std::uint64_t summary_start = offset_;
    std::string summary;
    std::vector<std::tuple<Op, std::uint64_t, std::uint64_t>> groups;
    auto group = [&](Op op, const std::string& records) {
        if (records.empty()) return;
        groups.emplace_back(op, summary_start + summary.size(), records.size());
        summary += records;
    };
    group(kSchema, schemas_);
    group(kChannel, channels_);
    group(kStatistics, statistics_record());
    group(kChunkIndex, index_records());
    group(kMetadataIndex, metadata_index_records());
    const std::uint64_t summary_offset_start = summary_start + summary.size();
    for (const auto& [op, start, length] : groups) {
        std::string c;
        put_u8(c, op);
        put_u64(c, start);
        put_u64(c, length);
        put_record(summary, kSummaryOffset, c);
    }
    // Footer: the summary CRC covers the summary, the summary offsets and
    // the footer up to the CRC field itself.
    std::string tail = summary;
    put_u8(tail, kFooter);
    put_u64(tail, 8 + 8 + 4);
    put_u64(tail, summary_start);
    put_u64(tail, summary_offset_start);
    put_u32(tail, crc32_of(0, tail));
    tail.append(kMagic, sizeof kMagic);
    emit(tail);
    if (::close(fd_) != 0 && error_.empty()) fail(std::string("close: ") + std::strerror(errno));
    fd_ = -1;
    return ok();
}

}  // namespace hilbench::mcap
