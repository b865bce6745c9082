// tms/distributed/communicator.hpp: the few MPI collectives the distributed layer uses, over a
// communicator it does not own (MPI_COMM_WORLD, or one split from it): reductions of a few numbers,
// a broadcast, and the all-to-all exchange of byte buffers that migration and gathering are made of.
// Every call here is collective: every rank of the communicator makes it, in the same order.
// It keeps the wall time this rank has spent inside its MPI calls (waited(): waiting for the others
// and moving bytes), shared by its copies: the measured-cost balance (DistributedOptions::balance)
// takes a rank's compute time as its step time less this.
// Host buffers only (a CUDA rank stages its data through the host; MPI need not be CUDA-aware).
#pragma once

#include <mpi.h>

#include <cstddef>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace tms::distributed {

// Raised on every rank when one rank's part of a collective step failed (the failing rank throws its
// own exception; the others this one, with its message).
struct RemoteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Communicator {
 public:
  explicit Communicator(MPI_Comm comm = MPI_COMM_WORLD) : comm_(comm) {
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) throw std::logic_error("tms::distributed::Communicator: MPI_Init has not been called");
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &size_);
  }
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }
  MPI_Comm comm() const { return comm_; }
  // Seconds this rank has spent inside this communicator's (and its copies') MPI calls.
  double waited() const { return *waited_; }

  // The largest / smallest / sum of each rank's value (NaN-safe max: a NaN anywhere gives NaN).
  double max(double v) const { return reduce(v, MPI_MAX); }
  double min(double v) const { return reduce(v, MPI_MIN); }
  long long sum(long long v) const {
    long long out = 0;
    timed([&] { MPI_Allreduce(&v, &out, 1, MPI_LONG_LONG, MPI_SUM, comm_); });
    return out;
  }
  // Element-wise sums of a vector of counts (every rank passes the same length).
  std::vector<long long> sum(const std::vector<long long>& v) const {
    std::vector<long long> out(v.size());
    timed([&] { MPI_Allreduce(v.data(), out.data(), static_cast<int>(v.size()), MPI_LONG_LONG, MPI_SUM, comm_); });
    return out;
  }
  // The largest of each rank's flags, element-wise (bit or for 0/1 flags).
  std::vector<int> max(const std::vector<int>& v) const {
    std::vector<int> out(v.size());
    timed([&] { MPI_Allreduce(v.data(), out.data(), static_cast<int>(v.size()), MPI_INT, MPI_MAX, comm_); });
    return out;
  }

  // Root's value of a trivially copyable value or of a vector of them, on every rank.
  template <class T>
  void broadcast(std::vector<T>& v, int from = 0) const {
    static_assert(std::is_trivially_copyable_v<T>);
    unsigned long long n = v.size();
    timed([&] { MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, from, comm_); });
    v.resize(n);
    broadcast_bytes(v.data(), n * sizeof(T), from);
  }
  template <class T>
  T broadcast_value(T v, int from = 0) const {
    static_assert(std::is_trivially_copyable_v<T>);
    broadcast_bytes(&v, sizeof(T), from);
    return v;
  }
  std::string broadcast(std::string s, int from = 0) const {
    std::vector<char> v(s.begin(), s.end());
    broadcast(v, from);
    return std::string(v.begin(), v.end());
  }

  // to[r] goes to rank r; returns what every rank sent to this one, concatenated in rank order (and,
  // in from_rank, where each rank's part starts: size() + 1 offsets in elements).
  template <class T>
  std::vector<T> exchange(const std::vector<std::vector<T>>& to, std::vector<std::size_t>* from_rank = nullptr) const {
    static_assert(std::is_trivially_copyable_v<T>);
    if (to.size() != static_cast<std::size_t>(size_))
      throw std::logic_error("tms::distributed::Communicator::exchange: one buffer per rank expected");
    std::vector<long long> send_count(size_), recv_count(size_);
    for (int r = 0; r < size_; ++r) send_count[r] = static_cast<long long>(to[r].size() * sizeof(T));
    timed([&] { MPI_Alltoall(send_count.data(), 1, MPI_LONG_LONG, recv_count.data(), 1, MPI_LONG_LONG, comm_); });
    std::vector<int> sc(size_), sd(size_), rc(size_), rd(size_);
    std::vector<char> send;
    long long s_total = 0, r_total = 0;
    for (int r = 0; r < size_; ++r) {
      sd[r] = checked_int(s_total);
      sc[r] = checked_int(send_count[r]);
      rd[r] = checked_int(r_total);
      rc[r] = checked_int(recv_count[r]);
      s_total += send_count[r];
      r_total += recv_count[r];
    }
    checked_int(s_total), checked_int(r_total);
    send.resize(static_cast<std::size_t>(s_total));
    for (int r = 0; r < size_; ++r)
      if (!to[r].empty()) std::memcpy(send.data() + sd[r], to[r].data(), to[r].size() * sizeof(T));
    std::vector<T> out(static_cast<std::size_t>(r_total) / sizeof(T));
    timed([&] { MPI_Alltoallv(send.data(), sc.data(), sd.data(), MPI_BYTE, out.data(), rc.data(), rd.data(), MPI_BYTE, comm_); });
    if (from_rank) {
      from_rank->assign(size_ + 1, 0);
      for (int r = 0; r < size_; ++r) (*from_rank)[r + 1] = (*from_rank)[r] + static_cast<std::size_t>(recv_count[r]) / sizeof(T);
    }
    return out;
  }

  // Every rank's vector on rank 0, concatenated in rank order (empty elsewhere).
  template <class T>
  std::vector<T> gather(const std::vector<T>& mine) const {
    std::vector<std::vector<T>> to(size_);
    to[0] = mine;
    return exchange(to);
  }

  // Point-to-point exchange with a few peers, for the ghost refresh: send[k] (send_count[k] elements
  // at send_offset[k]) goes to peer[k] and recv gets what each peer sends (recv_count, recv_offset).
  template <class T>
  void neighbour_exchange(const std::vector<int>& peers, const T* send, const std::vector<std::size_t>& send_offset,
                          T* recv, const std::vector<std::size_t>& recv_offset, int tag = 717) const {
    static_assert(std::is_trivially_copyable_v<T>);
    std::vector<MPI_Request> requests(2 * peers.size());
    for (std::size_t k = 0; k < peers.size(); ++k) {
      const std::size_t n = (recv_offset[k + 1] - recv_offset[k]) * sizeof(T);
      MPI_Irecv(recv + recv_offset[k], checked_int(static_cast<long long>(n)), MPI_BYTE, peers[k], tag, comm_, &requests[k]);
    }
    for (std::size_t k = 0; k < peers.size(); ++k) {
      const std::size_t n = (send_offset[k + 1] - send_offset[k]) * sizeof(T);
      MPI_Isend(send + send_offset[k], checked_int(static_cast<long long>(n)), MPI_BYTE, peers[k], tag, comm_,
                &requests[peers.size() + k]);
    }
    timed([&] { MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE); });
  }

 private:
  double reduce(double v, MPI_Op op) const {
    // MPI_MAX/MPI_MIN do not define NaN; carry "some rank has NaN" beside the value.
    const bool nan = v != v;
    int any_nan = nan, any = 0;
    timed([&] { MPI_Allreduce(&any_nan, &any, 1, MPI_INT, MPI_MAX, comm_); });
    if (any) return std::numeric_limits<double>::quiet_NaN();
    double out = 0;
    timed([&] { MPI_Allreduce(&v, &out, 1, MPI_DOUBLE, op, comm_); });
    return out;
  }
  void broadcast_bytes(void* data, std::size_t bytes, int from) const {
    const int n = checked_int(static_cast<long long>(bytes));
    timed([&] { MPI_Bcast(data, n, MPI_BYTE, from, comm_); });
  }
  template <class F>
  void timed(F&& call) const {
    const double start = MPI_Wtime();
    call();
    *waited_ += MPI_Wtime() - start;
  }
  static int checked_int(long long bytes) {
    if (bytes > std::numeric_limits<int>::max())
      throw std::length_error("tms::distributed: one message of " + std::to_string(bytes) +
                              " bytes; MPI's int counts allow at most 2^31 - 1 (use more ranks)");
    return static_cast<int>(bytes);
  }

  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  std::shared_ptr<double> waited_ = std::make_shared<double>(0.0);
};

// Where a rank runs: its rank among the ranks of the communicator that share its node (shared memory,
// MPI_Comm_split_type), how many do, and the node's name (MPI_Get_processor_name). One GPU per rank:
// tms::select_cuda_device(node_rank(comm).rank) (tms/backend/cuda_device.hpp). Collective.
struct NodeRank {
  int rank = 0;      // among the ranks on this node (0, 1, ...: the order of their ranks in comm)
  int size = 1;      // ranks on this node
  std::string host;  // the node's name
};
inline NodeRank node_rank(const Communicator& comm) {
  NodeRank n;
  MPI_Comm node = MPI_COMM_NULL;
  MPI_Comm_split_type(comm.comm(), MPI_COMM_TYPE_SHARED, comm.rank(), MPI_INFO_NULL, &node);
  MPI_Comm_rank(node, &n.rank);
  MPI_Comm_size(node, &n.size);
  MPI_Comm_free(&node);
  char name[MPI_MAX_PROCESSOR_NAME] = {};
  int length = 0;
  MPI_Get_processor_name(name, &length);
  n.host.assign(name, static_cast<std::size_t>(length));
  return n;
}

// Every rank's text on rank 0, in rank order (empty elsewhere). Collective.
inline std::vector<std::string> gather_text(const Communicator& comm, const std::string& mine) {
  const std::vector<long long> length = comm.gather(std::vector<long long>{static_cast<long long>(mine.size())});
  const std::vector<char> all = comm.gather(std::vector<char>(mine.begin(), mine.end()));
  std::vector<std::string> out;
  std::size_t at = 0;
  for (long long n : length) {
    out.emplace_back(all.begin() + static_cast<std::ptrdiff_t>(at), all.begin() + static_cast<std::ptrdiff_t>(at + static_cast<std::size_t>(n)));
    at += static_cast<std::size_t>(n);
  }
  return out;
}

// Runs f on this rank; returns what it threw (nullptr: nothing).
template <class F>
std::exception_ptr attempt(F&& f) {
  try {
    f();
  } catch (...) {
    return std::current_exception();
  }
  return nullptr;
}

// One reduction after a part that may have failed on some ranks: if any rank failed, every rank throws
// (the failing ones their own exception, the others RemoteError with the lowest failing rank's message);
// otherwise returns the largest of the ranks' flags. Collective.
inline int settle(const Communicator& comm, std::exception_ptr error, int flag) {
  const std::vector<int> r = comm.max(std::vector<int>{error ? comm.size() - comm.rank() : 0, flag});
  if (r[0] == 0) return r[1];
  const int failed = comm.size() - r[0];
  std::string message;
  if (comm.rank() == failed) {
    try {
      std::rethrow_exception(error);
    } catch (const std::exception& e) {
      message = e.what();
    } catch (...) {
      message = "an exception that is not a std::exception";
    }
  }
  message = comm.broadcast(message, failed);
  if (error) std::rethrow_exception(error);
  throw RemoteError("tms::distributed: rank " + std::to_string(failed) + " stopped: " + message);
}

}  // namespace tms::distributed
