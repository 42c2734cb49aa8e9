#include "pole_quad/bag/bag_file_check.h"

#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <vector>

namespace pole_quad {
namespace bag {
namespace {

// Hand-written: no library reads bag records without rosbag's own (unchecked) header parser.
constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr std::size_t kMagicSize = sizeof(kMagic) - 1;
constexpr int kOpMessage = 0x02, kOpBagHeader = 0x03, kOpIndex = 0x04, kOpChunk = 0x05,
              kOpChunkInfo = 0x06, kOpConnection = 0x07;

std::uint64_t le(const std::uint8_t* p, int n) {
  std::uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = v << 8 | p[i];
  return v;
}

std::string at(std::size_t offset) { return "record at byte " + std::to_string(offset) + ": "; }

struct Record {
  std::size_t offset = 0;  // of the record (its header length field)
  int op = -1;
  std::map<std::string, std::string> fields;
  std::size_t data = 0, data_len = 0;  // the data's offset and length
  std::set<std::size_t> inner;         // uncompressed chunk: record offsets inside its data
};

// A ros::Header-style field sequence in [pos, end): length, "name=value", repeated.
bool fields(const std::uint8_t* d, std::size_t pos, std::size_t end, std::size_t rec,
            std::map<std::string, std::string>* out, std::string* error) {
  while (pos < end) {
    if (end - pos < 4) {
      *error = at(rec) + "truncated header field length";
      return false;
    }
    const std::uint64_t len = le(d + pos, 4);
    pos += 4;
    if (len > end - pos) {
      *error = at(rec) + "header field length " + std::to_string(len) + " exceeds the " +
               std::to_string(end - pos) + " header bytes left";
      return false;
    }
    const char* f = reinterpret_cast<const char*>(d + pos);
    const void* eq = std::memchr(f, '=', len);
    if (eq == nullptr) {
      *error = at(rec) + "header field without '='";
      return false;
    }
    const std::size_t name_len = static_cast<const char*>(eq) - f;
    (*out)[std::string(f, name_len)] = std::string(f + name_len + 1, len - name_len - 1);
    pos += len;
  }
  return true;
}

// The records in [begin, end); nested: inside an uncompressed chunk.
bool walk(const std::uint8_t* d, std::size_t begin, std::size_t end, bool nested,
          const BagCheckParams& params, std::vector<Record>* out, std::string* error) {
  std::size_t pos = begin;
  while (pos < end) {
    Record r;
    r.offset = pos;
    if (end - pos < 4) {
      *error = at(r.offset) + "truncated header length";
      return false;
    }
    const std::uint64_t header_len = le(d + pos, 4);
    pos += 4;
    if (header_len > end - pos) {
      *error = at(r.offset) + "header length " + std::to_string(header_len) + " exceeds the " +
               std::to_string(end - pos) + " bytes left";
      return false;
    }
    if (!fields(d, pos, pos + header_len, r.offset, &r.fields, error)) return false;
    pos += header_len;
    const auto op = r.fields.find("op");
    if (op == r.fields.end() || op->second.size() != 1) {
      *error = at(r.offset) + "no one-byte op field";
      return false;
    }
    r.op = static_cast<std::uint8_t>(op->second[0]);
    if (end - pos < 4) {
      *error = at(r.offset) + "truncated data length";
      return false;
    }
    r.data_len = le(d + pos, 4);
    pos += 4;
    if (r.data_len > end - pos) {
      *error = at(r.offset) + "data length " + std::to_string(r.data_len) + " exceeds the " +
               std::to_string(end - pos) + " bytes left";
      return false;
    }
    r.data = pos;
    const bool known = nested ? (r.op == kOpMessage || r.op == kOpConnection)
                              : (r.op == kOpBagHeader || r.op == kOpChunk || r.op == kOpIndex ||
                                 r.op == kOpChunkInfo || r.op == kOpConnection);
    if (!known) {
      *error = at(r.offset) + "unexpected op " + std::to_string(r.op) +
               (nested ? " inside a chunk" : "");
      return false;
    }
    // A connection record's data is a connection header, parsed the same way.
    std::map<std::string, std::string> connection;
    if (r.op == kOpConnection &&
        !fields(d, r.data, r.data + r.data_len, r.offset, &connection, error))
      return false;
    if (r.op == kOpChunk && r.fields["compression"] != "none" && !params.allow_compressed_chunks) {
      *error = at(r.offset) + "chunk compressed with '" + r.fields["compression"] +
               "' (decompress the bag first: rosbag decompress)";
      return false;
    }
    if (r.op == kOpChunk && r.fields["compression"] == "none") {
      std::vector<Record> inner;
      if (!walk(d, r.data, r.data + r.data_len, true, params, &inner, error)) return false;
      for (const Record& i : inner) r.inner.insert(i.offset - r.data);
    }
    pos += r.data_len;
    out->push_back(std::move(r));
  }
  return true;
}

// An 8-byte (or 4-byte) little-endian field, or false when absent or of another size.
bool number(const Record& r, const char* name, std::size_t bytes, std::uint64_t* v) {
  const auto f = r.fields.find(name);
  if (f == r.fields.end() || f->second.size() != bytes) return false;
  *v = le(reinterpret_cast<const std::uint8_t*>(f->second.data()), static_cast<int>(bytes));
  return true;
}

}  // namespace

bool checkBagBytes(const std::uint8_t* data, std::size_t size, std::string* error,
                   const BagCheckParams& params) {
  if (size < kMagicSize || std::memcmp(data, kMagic, kMagicSize) != 0) {
    *error = "not a version 2.0 bag (no #ROSBAG V2.0 line)";
    return false;
  }
  std::vector<Record> records;
  if (!walk(data, kMagicSize, size, false, params, &records, error)) return false;
  // rosbag seeks to the positions records name: each must be the start of the right record.
  std::map<std::size_t, const Record*> by_offset;
  for (const Record& r : records) by_offset[r.offset] = &r;
  const Record* last_chunk = nullptr;
  for (const Record& r : records) {
    std::uint64_t v = 0, count = 0;
    if (r.op == kOpBagHeader) {
      if (!number(r, "index_pos", 8, &v) || (v != 0 && !by_offset.count(v))) {
        *error = at(r.offset) + "index_pos is not the start of a record";
        return false;
      }
    } else if (r.op == kOpChunkInfo) {
      const auto c = number(r, "chunk_pos", 8, &v) ? by_offset.find(v) : by_offset.end();
      if (c == by_offset.end() || c->second->op != kOpChunk) {
        *error = at(r.offset) + "chunk_pos is not the start of a chunk";
        return false;
      }
      if (!number(r, "count", 4, &count) || count * 8 != r.data_len) {
        *error = at(r.offset) + "chunk info count does not match its data";
        return false;
      }
    } else if (r.op == kOpChunk) {
      last_chunk = &r;
    } else if (r.op == kOpIndex) {
      if (!number(r, "count", 4, &count) || count * 12 != r.data_len) {
        *error = at(r.offset) + "index count does not match its data";
        return false;
      }
      // Offsets into an uncompressed chunk must be its records' starts (in a compressed one
      // they point into data only decompression reveals).
      if (last_chunk != nullptr && !last_chunk->inner.empty()) {
        for (std::uint64_t i = 0; i < count; ++i) {
          const std::uint64_t off = le(data + r.data + 12 * i + 8, 4);
          if (!last_chunk->inner.count(off)) {
            *error = at(r.offset) + "index entry " + std::to_string(i) +
                     " does not point at a record of its chunk";
            return false;
          }
        }
      }
    }
  }
  return true;
}

bool checkBagFile(const std::string& path, std::string* error, const BagCheckParams& params) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = "cannot open " + path;
    return false;
  }
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  if (!checkBagBytes(bytes.data(), bytes.size(), error, params)) {
    *error = path + ": " + *error;
    return false;
  }
  return true;
}

}  // namespace bag
}  // namespace pole_quad
