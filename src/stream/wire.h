#pragma once
/// @file
/// Messages on a file descriptor (a pipe): a header of one JSON object on
/// one line, then `bytes` raw bytes when the header says so:
///
///     {"type":"frame","w":640,"h":480,"bytes":921600}\n<921600 bytes>
///
/// The writer and the reader are used from one thread each.

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/json.h"

namespace mearm::stream {

/// A stream that broke (the other end gone, a malformed header).
class StreamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Message {
  nlohmann::json header;            ///< always has "type"
  std::vector<unsigned char> bytes;  ///< header["bytes"] of them, or none
  std::string type() const { return header.value("type", ""); }
};

/// Writes whole messages; throws StreamError when the reader has gone (EPIPE).
class Writer {
 public:
  explicit Writer(int fd) : fd_(fd) {}
  void Write(nlohmann::json header, const void* bytes = nullptr, std::size_t size = 0);

 private:
  void WriteAll(const void* data, std::size_t size);
  int fd_;
};

/// Reads messages; nullopt at a clean end of the stream (between messages).
/// Throws StreamError for a truncated message or a header that is not a
/// JSON object with a "type" (the line's first bytes named).
class Reader {
 public:
  explicit Reader(int fd) : fd_(fd) {}
  std::optional<Message> Next();
  /// A header larger than this is refused (a stream that is not ours).
  static constexpr std::size_t kMaxHeader = 1 << 20;
  /// As is a payload larger than this.
  static constexpr std::size_t kMaxBytes = 256u << 20;

 private:
  bool Fill();  // false at end of stream
  std::optional<std::string> Line();
  void Bytes(std::size_t n, std::vector<unsigned char>* out);
  int fd_;
  std::vector<char> buffer_ = std::vector<char>(1 << 16);
  std::size_t begin_ = 0, end_ = 0;
};

/// One command line of the control direction (front end → trial), its words.
std::vector<std::string> SplitWords(std::string_view line);

}  // namespace mearm::stream
