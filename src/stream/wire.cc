#include "stream/wire.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace mearm::stream {

void Writer::WriteAll(const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd_, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw StreamError(std::string("event stream: ") + std::strerror(errno));
    p += n;
    size -= static_cast<std::size_t>(n);
  }
}

void Writer::Write(nlohmann::json header, const void* bytes, std::size_t size) {
  if (size > 0) header["bytes"] = size;
  std::string line = header.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  line += '\n';
  WriteAll(line.data(), line.size());
  if (size > 0) WriteAll(bytes, size);
}

bool Reader::Fill() {
  if (begin_ > 0) {
    std::copy(buffer_.begin() + static_cast<std::ptrdiff_t>(begin_), buffer_.begin() + static_cast<std::ptrdiff_t>(end_),
              buffer_.begin());
    end_ -= begin_;
    begin_ = 0;
  }
  if (end_ == buffer_.size()) buffer_.resize(buffer_.size() * 2);
  for (;;) {
    const ssize_t n = ::read(fd_, buffer_.data() + end_, buffer_.size() - end_);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw StreamError(std::string("event stream: ") + std::strerror(errno));
    end_ += static_cast<std::size_t>(n);
    return n > 0;
  }
}

std::optional<std::string> Reader::Line() {
  std::size_t scanned = 0;  // bytes after begin_ known to hold no newline
  for (;;) {
    const auto from = buffer_.begin() + static_cast<std::ptrdiff_t>(begin_ + scanned);
    const auto to = buffer_.begin() + static_cast<std::ptrdiff_t>(end_);
    const auto nl = std::find(from, to, '\n');
    if (nl != to) {
      std::string line(buffer_.begin() + static_cast<std::ptrdiff_t>(begin_), nl);
      begin_ = static_cast<std::size_t>(nl - buffer_.begin()) + 1;
      return line;
    }
    scanned = end_ - begin_;
    if (scanned > kMaxHeader) throw StreamError("event stream: a header longer than 1 MiB (not a trial's stream)");
    if (!Fill()) {
      if (scanned == 0) return std::nullopt;
      throw StreamError("event stream: ended inside a header");
    }
  }
}

void Reader::Bytes(std::size_t n, std::vector<unsigned char>* out) {
  out->resize(n);
  std::size_t got = 0;
  while (got < n) {
    if (begin_ == end_ && !Fill()) throw StreamError("event stream: ended inside a message's bytes");
    const std::size_t take = std::min(n - got, end_ - begin_);
    std::memcpy(out->data() + got, buffer_.data() + begin_, take);
    begin_ += take;
    got += take;
  }
}

std::optional<Message> Reader::Next() {
  const std::optional<std::string> line = Line();
  if (!line) return std::nullopt;
  Message m;
  m.header = nlohmann::json::parse(*line, nullptr, /*allow_exceptions=*/false);
  if (!m.header.is_object() || !m.header.contains("type") || !m.header["type"].is_string()) {
    throw StreamError("event stream: not a message: '" + line->substr(0, 40) + "'");
  }
  if (m.header.contains("bytes")) {
    const nlohmann::json& b = m.header["bytes"];
    if (!b.is_number_unsigned() || b.get<std::size_t>() > kMaxBytes) {
      throw StreamError("event stream: " + m.type() + ": bytes must be a count up to 256 MiB");
    }
    Bytes(b.get<std::size_t>(), &m.bytes);
  }
  return m;
}

std::vector<std::string> SplitWords(std::string_view line) {
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) words.emplace_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

}  // namespace mearm::stream
