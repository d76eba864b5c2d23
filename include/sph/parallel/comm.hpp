#pragma once
// The communication interface the solver sees: rank, size, reductions, a personalised exchange
// with any rank, a gather to rank 0. SerialComm (here) is the one-rank case; the MPI one lives in
// src/mpi_comm.cpp, the only file that includes mpi.h, so nothing else depends on MPI.

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <vector>

#include "sph/data/exact_sum.hpp"

namespace sph {

using Bytes = std::vector<std::byte>;

class Comm {
public:
    virtual ~Comm() = default;
    virtual int rank() const = 0;
    virtual int size() const = 0;
    /// The ranks of the job on this machine, this one included: they share its cores.
    virtual int ranks_on_this_machine() const = 0;
    /// Element-wise sum over all ranks, in place. Integers, so the result is exact.
    virtual void sum_all(std::span<std::int64_t> values) = 0;
    /// Element-wise largest value over all ranks, in place (exact: max does not round).
    virtual void max_all(std::span<double> values) = 0;
    /// The largest `value` over all ranks.
    double max_all(double value) {
        max_all(std::span<double>(&value, 1));
        return value;
    }
    /// True on every rank when `flag` is true on any rank.
    virtual bool any(bool flag) = 0;
    /// Sends to_rank[d] to rank d (to_rank has size() entries); returns what each rank sent to
    /// this one, indexed by the sender.
    virtual std::vector<Bytes> exchange(const std::vector<Bytes>& to_rank) = 0;
    /// Sends to_each[k] to neighbours[k] and returns what each of them sent to this rank, in the
    /// same order; an empty message is still sent. Only the named ranks take part, and each must
    /// name this one in its own call: the cost grows with the neighbours, not with size().
    virtual std::vector<Bytes> exchange_with_neighbours(std::span<const int> neighbours,
                                                        const std::vector<Bytes>& to_each) = 0;
    /// Rank 0 gets every rank's `bytes`, indexed by rank; the others get an empty vector.
    virtual std::vector<Bytes> gather_to_root(const Bytes& bytes) = 0;
    /// Ends every rank of the job at once, for failures that the ranks cannot agree on.
    [[noreturn]] virtual void abort(int exit_code) = 0;
};

/// Replaces every accumulator by its exact sum over all ranks, in one reduction.
void sum_all(Comm& comm, std::initializer_list<ExactSum*> sums);

/// One rank: every collective is the identity.
class SerialComm final : public Comm {
public:
    int rank() const override { return 0; }
    int size() const override { return 1; }
    int ranks_on_this_machine() const override { return 1; }
    void sum_all(std::span<std::int64_t>) override {}
    void max_all(std::span<double>) override {}
    using Comm::max_all;
    bool any(bool flag) override { return flag; }
    std::vector<Bytes> exchange(const std::vector<Bytes>& to_rank) override { return to_rank; }
    /// A single rank has no neighbours.
    std::vector<Bytes> exchange_with_neighbours(std::span<const int> neighbours,
                                                const std::vector<Bytes>& to_each) override;
    std::vector<Bytes> gather_to_root(const Bytes& bytes) override { return {bytes}; }
    [[noreturn]] void abort(int exit_code) override;
};

}  // namespace sph
