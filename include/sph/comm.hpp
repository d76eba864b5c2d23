#pragma once
// The communication interface the solver sees. A serial implementation lives here; the MPI one
// lives in a single translation unit of its own, so nothing else depends on MPI.

#include "sph/exact_sum.hpp"

namespace sph {

class Comm {
public:
    virtual ~Comm() = default;
    virtual int rank() const = 0;
    virtual int size() const = 0;
    /// Replaces `sum` on every rank by the exact sum over all ranks.
    virtual void sum_all(ExactSum& sum) = 0;
    /// The largest `value` over all ranks (exact: max does not round).
    virtual double max_all(double value) = 0;
};

/// One rank: every collective is the identity.
class SerialComm final : public Comm {
public:
    int rank() const override { return 0; }
    int size() const override { return 1; }
    void sum_all(ExactSum&) override {}
    double max_all(double value) override { return value; }
};

}  // namespace sph
