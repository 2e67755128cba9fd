#include "app/mpi_comm.h"

#include <radiant/error.h>

#include <chrono>
#include <climits>
#include <thread>

namespace radiant::mpi {

int rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int size() {
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

void nap() { std::this_thread::sleep_for(std::chrono::microseconds(200)); }

void wait(MPI_Request& request) {
  for (;;) {
    int done = 0;
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    nap();
  }
}

void broadcast(Bytes& bytes) {
  uint64_t n = bytes.size();
  MPI_Request r;
  MPI_Ibcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD, &r);
  wait(r);
  bytes.resize(n);
  MPI_Ibcast(bytes.data(), int(n), MPI_BYTE, 0, MPI_COMM_WORLD, &r);
  wait(r);
}

std::optional<Message> poll(int source) {
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
  if (!flag) return std::nullopt;
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  Message m;
  m.source = status.MPI_SOURCE;
  m.tag = status.MPI_TAG;
  m.bytes.resize(size_t(count));
  MPI_Recv(m.bytes.data(), count, MPI_BYTE, m.source, m.tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return m;
}

void Outbox::post(int dest, int tag, Bytes bytes) {
  m_bytes += bytes.size();
  m_pending.push_back({MPI_REQUEST_NULL, std::move(bytes)});
  Pending& p = m_pending.back();
  MPI_Isend(p.bytes.data(), int(p.bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD, &p.request);
}

bool Outbox::progress() {
  for (auto it = m_pending.begin(); it != m_pending.end();) {
    int done = 0;
    MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
    it = done ? m_pending.erase(it) : std::next(it);
  }
  return m_pending.empty();
}

void Outbox::flush() {
  while (!progress()) nap();
}

Agreement agree(int code, const std::string& message) {
  Agreement a;
  MPI_Request r;
  MPI_Iallreduce(&code, &a.code, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD, &r);
  wait(r);
  if (a.code == 0) return a;
  const int me = rank(), candidate = code == a.code ? me : INT_MAX;
  MPI_Iallreduce(&candidate, &a.rank, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD, &r);
  wait(r);
  if (a.rank == 0 || (me != 0 && me != a.rank)) return a;
  if (me == a.rank) {
    Outbox out;
    out.post(0, kError, Bytes(message.begin(), message.end()));
    out.flush();
    return a;
  }
  for (;;) {
    if (std::optional<Message> m = poll(a.rank); m && m->tag == kError) {
      a.message.assign(m->bytes.begin(), m->bytes.end());
      return a;
    }
    nap();
  }
}

std::vector<int> gather(int value) {
  std::vector<int> all(rank() == 0 ? size_t(size()) : 0);
  MPI_Request r;
  MPI_Igather(&value, 1, MPI_INT, all.data(), 1, MPI_INT, 0, MPI_COMM_WORLD, &r);
  wait(r);
  return all;
}

Writer& Writer::put_string(const std::string& s) {
  put<uint64_t>(s.size());
  bytes.insert(bytes.end(), s.begin(), s.end());
  return *this;
}

std::string Reader::get_string() {
  const uint64_t n = get<uint64_t>();
  need(n);
  std::string s(m_bytes.begin() + long(m_at), m_bytes.begin() + long(m_at + n));
  m_at += n;
  return s;
}

void Reader::need(size_t n) const {
  if (m_at + n > m_bytes.size()) throw RenderError("radiant-mpi: a message from another rank is cut short");
}

}  // namespace radiant::mpi
