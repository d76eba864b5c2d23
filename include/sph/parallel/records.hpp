#pragma once
// Values as bytes between ranks: the one place that knows how a record is laid out on the wire.
// Records are trivially copyable structs, sent between processes of the same program.

#include <cstring>
#include <span>
#include <type_traits>
#include <vector>

#include "sph/parallel/comm.hpp"

namespace sph {

template <typename Record>
void append_record(Bytes& bytes, const Record& record) {
    static_assert(std::is_trivially_copyable_v<Record>);
    const auto* raw = reinterpret_cast<const std::byte*>(&record);
    bytes.insert(bytes.end(), raw, raw + sizeof record);
}

template <typename Record>
std::vector<Record> records_of(const Bytes& bytes) {
    static_assert(std::is_trivially_copyable_v<Record>);
    std::vector<Record> records(bytes.size() / sizeof(Record));
    if (!records.empty()) std::memcpy(records.data(), bytes.data(), records.size() * sizeof(Record));
    return records;
}

/// Rank 0 gets every rank's `values`, indexed by rank; the others get nothing. Collective.
template <typename Record>
std::vector<std::vector<Record>> gather_records(Comm& comm, std::span<const Record> values) {
    static_assert(std::is_trivially_copyable_v<Record>);
    const auto* raw = reinterpret_cast<const std::byte*>(values.data());
    std::vector<std::vector<Record>> per_rank;
    for (const Bytes& from : comm.gather_to_root(Bytes(raw, raw + values.size_bytes()))) {
        per_rank.push_back(records_of<Record>(from));
    }
    return per_rank;
}

}  // namespace sph
