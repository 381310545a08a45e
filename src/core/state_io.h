// The bytes of a render's state for checkpoints: plain values and vectors of them appended to a
// buffer in the machine's own layout (a checkpoint is resumed by the same build on the same kind of
// machine; the file's header says which), and read back with every length checked, so that a
// damaged or truncated state is refused instead of read past its end.
#pragma once
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace neumann {

class StateWriter {
  public:
    template <class T>
    void put(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        const char* p = reinterpret_cast<const char*>(&v);
        bytes_.append(p, sizeof(T));
    }
    template <class T>
    void put_vector(const std::vector<T>& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        put(uint64_t(v.size()));
        if (!v.empty()) bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    }
    void put_string(const std::string& s) {
        put(uint64_t(s.size()));
        bytes_ += s;
    }
    /// A tag that load checks, so that states of different kinds are never mixed up.
    void tag(const char* t) { put_string(t); }
    std::string take() { return std::move(bytes_); }
    const std::string& bytes() const { return bytes_; }

  private:
    std::string bytes_;
};

class StateReader {
  public:
    explicit StateReader(const std::string& bytes) : p_(bytes.data()), end_(bytes.data() + bytes.size()) {}
    /// False from the first failed read on: the caller checks ok() once at the end.
    bool ok() const { return ok_; }
    bool at_end() const { return p_ == end_; }

    template <class T>
    T get() {
        static_assert(std::is_trivially_copyable_v<T>);
        T v{};
        if (!ok_ || size_t(end_ - p_) < sizeof(T)) { ok_ = false; return v; }
        std::memcpy(&v, p_, sizeof(T));
        p_ += sizeof(T);
        return v;
    }
    template <class T>
    bool get_vector(std::vector<T>& v, uint64_t max_count = uint64_t(1) << 40) {
        static_assert(std::is_trivially_copyable_v<T>);
        const uint64_t n = get<uint64_t>();
        if (!ok_ || n > max_count || n > uint64_t(end_ - p_) / sizeof(T)) { ok_ = false; return false; }
        v.resize(size_t(n));
        if (n) std::memcpy(v.data(), p_, size_t(n) * sizeof(T));
        p_ += size_t(n) * sizeof(T);
        return true;
    }
    std::string get_string() {
        const uint64_t n = get<uint64_t>();
        if (!ok_ || n > uint64_t(end_ - p_)) { ok_ = false; return {}; }
        std::string s(p_, size_t(n));
        p_ += n;
        return s;
    }
    /// Reads a tag and checks it; a mismatch fails the reader.
    bool expect(const char* t) {
        if (get_string() != t) ok_ = false;
        return ok_;
    }
    void fail() { ok_ = false; }

  private:
    const char* p_;
    const char* end_;
    bool ok_ = true;
};

}  // namespace neumann
