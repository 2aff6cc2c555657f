// The event stream's framing: whole messages through a real pipe, and every
// way a stream can be cut or be something else named.
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "stream/wire.h"

namespace mearm::stream {
namespace {

struct PipeFds {
  int r = -1, w = -1;
  PipeFds() {
    int fds[2];
    EXPECT_EQ(::pipe(fds), 0);
    r = fds[0], w = fds[1];
  }
  ~PipeFds() {
    if (r >= 0) ::close(r);
    if (w >= 0) ::close(w);
  }
  void CloseWrite() { ::close(w), w = -1; }
};

// Bytes written raw, then read back as messages.
std::vector<Message> ReadAll(const std::string& raw, std::string* error = nullptr) {
  PipeFds p;
  std::thread writer([&] {
    EXPECT_EQ(::write(p.w, raw.data(), raw.size()), static_cast<ssize_t>(raw.size()));
    p.CloseWrite();
  });
  std::vector<Message> got;
  Reader reader(p.r);
  try {
    while (std::optional<Message> m = reader.Next()) got.push_back(std::move(*m));
  } catch (const StreamError& e) {
    if (error) *error = e.what();
  }
  char drain[4096];  // the rest, so the writer finishes
  while (::read(p.r, drain, sizeof drain) > 0) {
  }
  writer.join();
  return got;
}

TEST(Wire, MessagesWithAndWithoutBytesArriveWholeAndInOrder) {
  PipeFds p;
  std::vector<unsigned char> frame(640 * 480 * 3);  // larger than a pipe's buffer
  for (std::size_t i = 0; i < frame.size(); ++i) frame[i] = static_cast<unsigned char>(i * 7);
  std::thread writer([&] {
    Writer w(p.w);
    w.Write({{"type", "start"}, {"scene", "paper12"}});
    w.Write({{"type", "frame"}, {"w", 640}}, frame.data(), frame.size());
    w.Write({{"type", "notice"}, {"text", "line\nbreak \"quoted\""}});
    p.CloseWrite();
  });
  Reader r(p.r);
  const std::optional<Message> a = r.Next(), b = r.Next(), c = r.Next(), end = r.Next();
  writer.join();
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(a->type(), "start");
  EXPECT_EQ(a->header["scene"], "paper12");
  EXPECT_TRUE(a->bytes.empty());
  EXPECT_EQ(b->type(), "frame");
  EXPECT_EQ(b->bytes, frame);
  EXPECT_EQ(c->header["text"], "line\nbreak \"quoted\"");  // a newline inside a string stays escaped
  EXPECT_FALSE(end.has_value());  // a clean end between messages
}

TEST(Wire, ACutOrForeignStreamIsNamed) {
  std::string error;
  ReadAll("{\"type\":\"frame\",\"bytes\":10}\nabc", &error);
  EXPECT_EQ(error, "event stream: ended inside a message's bytes");
  ReadAll("{\"type\":\"sta", &error);
  EXPECT_EQ(error, "event stream: ended inside a header");
  ReadAll("GIF89a\n", &error);
  EXPECT_EQ(error, "event stream: not a message: 'GIF89a'");
  ReadAll("[1,2]\n", &error);
  EXPECT_NE(error.find("not a message"), std::string::npos);
  ReadAll("{\"type\":7}\n", &error);
  EXPECT_NE(error.find("not a message"), std::string::npos);
  ReadAll("{\"type\":\"frame\",\"bytes\":-1}\n", &error);
  EXPECT_EQ(error, "event stream: frame: bytes must be a count up to 256 MiB");
  ReadAll("{\"type\":\"frame\",\"bytes\":1e300}\n", &error);
  EXPECT_EQ(error, "event stream: frame: bytes must be a count up to 256 MiB");
  ReadAll("{\"type\":\"frame\",\"bytes\":999999999999}\n", &error);
  EXPECT_EQ(error, "event stream: frame: bytes must be a count up to 256 MiB");
  ReadAll(std::string(2u << 20, 'x'), &error);
  EXPECT_EQ(error, "event stream: a header longer than 1 MiB (not a trial's stream)");
}

TEST(Wire, AWriterWhoseReaderHasGoneThrowsInsteadOfDying) {
  PipeFds p;
  ::close(p.r), p.r = -1;
  struct sigaction ignore {}, old {};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ignore, &old);
  Writer w(p.w);
  EXPECT_THROW(w.Write({{"type", "end"}}), StreamError);
  ::sigaction(SIGPIPE, &old, nullptr);
}

TEST(Wire, CommandsSplitIntoWords) {
  EXPECT_EQ(SplitWords("  pick  1.5\t-2 \r"), (std::vector<std::string>{"pick", "1.5", "-2"}));
  EXPECT_TRUE(SplitWords(" \t ").empty());
}

}  // namespace
}  // namespace mearm::stream
