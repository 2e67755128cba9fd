// The little of MPI that radiant-mpi uses (docs/scale_out.md), in one
// place: the only files that include <mpi.h> are app/mpi_*.cpp. Every wait
// polls with short sleeps instead of MPI's busy loops, so a rank that waits
// leaves its core to the ranks and threads that render (2 ranks on 2 cores).
#pragma once

#include <mpi.h>

#include <cstdint>
#include <cstring>
#include <list>
#include <optional>
#include <string>
#include <vector>

namespace radiant::mpi {

using Bytes = std::vector<uint8_t>;

// The messages between rank 0 and the others, by tag.
enum Tag : int {
  kTile = 1,    // rank 0 -> rank: a tile to render, with its pixels' states
  kResult = 2,  // rank -> rank 0: the tile rendered, its states and counts
  kEnd = 3,     // rank 0 -> rank: no more tiles
  kStats = 4,   // rank -> rank 0: its figures, its last message
  kError = 5,   // rank -> rank 0: why it could not load the scene
};

int rank();
int size();

// Waits for the request to complete, sleeping between tests.
void wait(MPI_Request& request);

// Rank 0's `bytes` to every rank (collective).
void broadcast(Bytes& bytes);

// A received message.
struct Message {
  int source = 0, tag = 0;
  Bytes bytes;
};
// The next message from `source` (MPI_ANY_SOURCE: any) if one has arrived.
std::optional<Message> poll(int source);

// Sends that complete in the background; the buffers live until they do.
class Outbox {
 public:
  void post(int dest, int tag, Bytes bytes);
  // Frees the sends that completed; true when none is left.
  bool progress();
  void flush();
  uint64_t bytes_sent() const { return m_bytes; }

 private:
  struct Pending {
    MPI_Request request;
    Bytes bytes;
  };
  std::list<Pending> m_pending;
  uint64_t m_bytes = 0;
};

// Every rank's exit status so far (collective): the worst one, and the
// message of the lowest rank that has it (sent to rank 0; empty elsewhere).
struct Agreement {
  int code = 0;
  int rank = 0;
  std::string message;
};
Agreement agree(int code, const std::string& message);

// Every rank's `value`, on rank 0 (collective; empty elsewhere).
std::vector<int> gather(int value);

// Plain values and strings in and out of a byte buffer.
class Writer {
 public:
  template <typename T>
  Writer& put(const T& v) {
    const size_t at = bytes.size();
    bytes.resize(at + sizeof(T));
    std::memcpy(bytes.data() + at, &v, sizeof(T));
    return *this;
  }
  Writer& put_string(const std::string& s);
  Bytes bytes;
};
class Reader {
 public:
  explicit Reader(const Bytes& bytes) : m_bytes(bytes) {}
  template <typename T>
  T get() {
    T v{};
    need(sizeof(T));
    std::memcpy(&v, m_bytes.data() + m_at, sizeof(T));
    m_at += sizeof(T);
    return v;
  }
  std::string get_string();
  size_t offset() const { return m_at; }

 private:
  void need(size_t n) const;
  const Bytes& m_bytes;
  size_t m_at = 0;
};

// Sleeps the polling interval.
void nap();

}  // namespace radiant::mpi
