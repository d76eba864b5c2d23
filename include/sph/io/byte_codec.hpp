#pragma once
// Values as portable bytes, for files that another machine or build may read back (checkpoints):
// fixed widths, little-endian whatever the host, doubles as their IEEE 754 bits. Between ranks of
// one run, parallel/records.hpp sends structs as they are in memory instead.

#include <bit>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sph {

class ByteWriter {
public:
    void u8(std::uint8_t value) { bytes_.push_back(static_cast<char>(value)); }
    void u32(std::uint32_t value) { unsigned_bytes(value, 4); }
    void u64(std::uint64_t value) { unsigned_bytes(value, 8); }
    void i64(std::int64_t value) { u64(static_cast<std::uint64_t>(value)); }
    void f64(double value) { u64(std::bit_cast<std::uint64_t>(value)); }
    void boolean(bool value) { u8(value ? 1 : 0); }
    /// A length, then the bytes.
    void text(std::string_view value) {
        u64(value.size());
        bytes_.append(value);
    }
    void f64s(const std::vector<double>& values) {
        u64(values.size());
        for (const double v : values) f64(v);
    }
    void i64s(const std::vector<std::int64_t>& values) {
        u64(values.size());
        for (const std::int64_t v : values) i64(v);
    }

    const std::string& bytes() const { return bytes_; }
    std::string take() { return std::move(bytes_); }

private:
    void unsigned_bytes(std::uint64_t value, int count) {
        for (int b = 0; b < count; ++b) bytes_.push_back(static_cast<char>((value >> (8 * b)) & 0xff));
    }
    std::string bytes_;
};

/// Reading past the end of the bytes, or a length longer than what is left.
class TruncatedBytes : public std::runtime_error {
public:
    TruncatedBytes() : std::runtime_error("ends early") {}
};

class ByteReader {
public:
    explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}

    std::uint8_t u8() { return static_cast<std::uint8_t>(unsigned_bytes(1)); }
    std::uint32_t u32() { return static_cast<std::uint32_t>(unsigned_bytes(4)); }
    std::uint64_t u64() { return unsigned_bytes(8); }
    std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
    double f64() { return std::bit_cast<double>(u64()); }
    bool boolean() { return u8() != 0; }
    std::string text() {
        const std::uint64_t size = length(1);
        std::string value(bytes_.substr(at_, size));
        at_ += size;
        return value;
    }
    std::vector<double> f64s() {
        std::vector<double> values(length(8));
        for (double& v : values) v = f64();
        return values;
    }
    std::vector<std::int64_t> i64s() {
        std::vector<std::int64_t> values(length(8));
        for (std::int64_t& v : values) v = i64();
        return values;
    }

    bool at_end() const { return at_ == bytes_.size(); }

private:
    // A count of items of `size` bytes each, checked against what is left before anything is
    // allocated: a corrupt length must not ask for terabytes.
    std::uint64_t length(std::uint64_t size) {
        const std::uint64_t count = u64();
        if (count > (bytes_.size() - at_) / size) throw TruncatedBytes();
        return count;
    }
    std::uint64_t unsigned_bytes(int count) {
        if (bytes_.size() - at_ < static_cast<std::size_t>(count)) throw TruncatedBytes();
        std::uint64_t value = 0;
        for (int b = 0; b < count; ++b) value |= std::uint64_t{static_cast<unsigned char>(bytes_[at_ + b])} << (8 * b);
        at_ += static_cast<std::size_t>(count);
        return value;
    }
    std::string_view bytes_;
    std::size_t at_ = 0;
};

}  // namespace sph
