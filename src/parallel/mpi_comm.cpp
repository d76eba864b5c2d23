// The only translation unit that talks to MPI.

#include "sph/parallel/mpi_comm.hpp"

#include <mpi.h>

#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

namespace sph {
namespace {

// MPI counts are int: refuse rather than overflow.
int as_count(std::size_t n) {
    if (n > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
        throw std::runtime_error("message of " + std::to_string(n) + " bytes exceeds MPI's int counts");
    }
    return static_cast<int>(n);
}

class MpiComm final : public Comm {
public:
    MpiComm(int& argc, char**& argv) {
        // Rank 0 runs an output thread beside the solver; only the main thread calls MPI.
        int provided = MPI_THREAD_SINGLE;
        MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
        MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
        MPI_Comm_size(MPI_COMM_WORLD, &size_);
        if (provided < MPI_THREAD_FUNNELED) {
            MPI_Finalize();
            throw std::runtime_error("this MPI does not allow threads beside the one calling it (MPI_THREAD_FUNNELED)");
        }
        // The ranks that share this machine's memory, asked of MPI itself rather than of one
        // MPI's environment variables.
        MPI_Comm machine = MPI_COMM_NULL;
        MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &machine);
        if (machine != MPI_COMM_NULL) {
            MPI_Comm_size(machine, &ranks_on_this_machine_);
            MPI_Comm_free(&machine);
        }
    }
    ~MpiComm() override { MPI_Finalize(); }
    MpiComm(const MpiComm&) = delete;
    MpiComm& operator=(const MpiComm&) = delete;

    int rank() const override { return rank_; }
    int size() const override { return size_; }
    int ranks_on_this_machine() const override { return ranks_on_this_machine_; }

    void sum_all(std::span<std::int64_t> values) override {
        MPI_Allreduce(MPI_IN_PLACE, values.data(), as_count(values.size()), MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
    }

    void max_all(std::span<double> values) override {
        MPI_Allreduce(MPI_IN_PLACE, values.data(), as_count(values.size()), MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    }
    using Comm::max_all;

    bool any(bool flag) override {
        int value = flag ? 1 : 0;
        MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
        return value != 0;
    }

    std::vector<Bytes> exchange(const std::vector<Bytes>& to_rank) override {
        std::vector<int> send_counts(size_), recv_counts(size_), send_displs(size_), recv_displs(size_);
        std::size_t send_total = 0;
        for (int d = 0; d < size_; ++d) {
            send_counts[d] = as_count(to_rank[d].size());
            send_displs[d] = as_count(send_total);
            send_total += to_rank[d].size();
        }
        MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
        std::size_t recv_total = 0;
        for (int s = 0; s < size_; ++s) {
            recv_displs[s] = as_count(recv_total);
            recv_total += static_cast<std::size_t>(recv_counts[s]);
        }
        Bytes send(send_total), recv(recv_total);
        for (int d = 0; d < size_; ++d) std::copy(to_rank[d].begin(), to_rank[d].end(), send.begin() + send_displs[d]);
        MPI_Alltoallv(send.data(), send_counts.data(), send_displs.data(), MPI_BYTE, recv.data(), recv_counts.data(),
                      recv_displs.data(), MPI_BYTE, MPI_COMM_WORLD);
        std::vector<Bytes> from_rank(size_);
        for (int s = 0; s < size_; ++s) {
            from_rank[s].assign(recv.begin() + recv_displs[s], recv.begin() + recv_displs[s] + recv_counts[s]);
        }
        return from_rank;
    }

    std::vector<Bytes> exchange_with_neighbours(std::span<const int> neighbours,
                                                const std::vector<Bytes>& to_each) override {
        // One message each way per neighbour: the receiver learns the length by probing, so no
        // round of counts goes first. Messages between two ranks with one tag arrive in the
        // order they were sent, so successive exchanges cannot mix.
        constexpr int tag = 17;
        const std::size_t n = neighbours.size();
        std::vector<MPI_Request> sends(n, MPI_REQUEST_NULL);
        for (std::size_t k = 0; k < n; ++k) {
            MPI_Isend(to_each[k].data(), as_count(to_each[k].size()), MPI_BYTE, neighbours[k], tag, MPI_COMM_WORLD,
                      &sends[k]);
        }
        std::vector<Bytes> from_each(n);
        for (std::size_t k = 0; k < n; ++k) {
            MPI_Message message = MPI_MESSAGE_NULL;
            MPI_Status status;
            MPI_Mprobe(neighbours[k], tag, MPI_COMM_WORLD, &message, &status);
            int count = 0;
            MPI_Get_count(&status, MPI_BYTE, &count);
            from_each[k].resize(static_cast<std::size_t>(count));
            MPI_Mrecv(from_each[k].data(), count, MPI_BYTE, &message, MPI_STATUS_IGNORE);
        }
        MPI_Waitall(static_cast<int>(n), sends.data(), MPI_STATUSES_IGNORE);
        return from_each;
    }

    std::vector<Bytes> gather_to_root(const Bytes& bytes) override {
        int count = as_count(bytes.size());
        std::vector<int> counts(rank_ == 0 ? size_ : 0), displs(rank_ == 0 ? size_ : 0);
        MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
        std::size_t total = 0;
        for (int s = 0; s < static_cast<int>(counts.size()); ++s) {
            displs[s] = as_count(total);
            total += static_cast<std::size_t>(counts[s]);
        }
        Bytes all(total);
        MPI_Gatherv(bytes.data(), count, MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE, 0,
                    MPI_COMM_WORLD);
        std::vector<Bytes> from_rank(counts.size());
        for (std::size_t s = 0; s < counts.size(); ++s) {
            from_rank[s].assign(all.begin() + displs[s], all.begin() + displs[s] + counts[s]);
        }
        return from_rank;
    }

    [[noreturn]] void abort(int exit_code) override {
        MPI_Abort(MPI_COMM_WORLD, exit_code);
        std::abort();  // MPI_Abort does not return; this tells the compiler so
    }

private:
    int rank_ = 0, size_ = 1, ranks_on_this_machine_ = 1;
};

}  // namespace

std::string mpi_library() {
    char version[MPI_MAX_LIBRARY_VERSION_STRING];
    int length = 0;
    MPI_Get_library_version(version, &length);
    std::string text(version, static_cast<std::size_t>(length));
    text = text.substr(0, text.find_first_of("\n,"));  // its first words: the name and the version
    return text + " (MPI " + std::to_string(MPI_VERSION) + "." + std::to_string(MPI_SUBVERSION) + ")";
}

std::unique_ptr<Comm> make_world_comm(int& argc, char**& argv) {
    if (!started_by_launcher()) return std::make_unique<SerialComm>();
    // hwloc, which MPI_Init loads, would open the X displays :0 to :9 to look for GPUs (its GL
    // plugin): a server there that stops during the probe ends this process through Xlib. The
    // user's own setting wins.
    setenv("HWLOC_COMPONENTS", "-gl", 0);
    return std::make_unique<MpiComm>(argc, argv);
}

}  // namespace sph
